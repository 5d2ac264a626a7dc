# experiments: analytic references and recorders of the paper's experiments (Sect. VI), run by
# `hyfcq experiment NAME`. Pure reference library + component glue.
add_library(hyfcq_experiments src/reference_curve.cpp)
target_include_directories(hyfcq_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_experiments PUBLIC hyfcq_common Eigen3::Eigen)  # never DDS
hyfcq_add_gtest(NAME experiments_reference_test SOURCES test/reference_curve_test.cpp
                LIBS hyfcq_experiments)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
