# experiments: analytic references and recorders of the paper's experiments (Sect. VI), run by
# `hyfcq experiment NAME`. Pure reference library + component glue.
hyfcq_add_library(NAME hyfcq_experiments SOURCES src/reference_curve.cpp LIBS hyfcq_common Eigen3::Eigen)  # never DDS
hyfcq_add_gtest(NAME experiments_reference_test SOURCES test/reference_curve_test.cpp
                LIBS hyfcq_experiments)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
