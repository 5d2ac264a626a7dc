# mission_monitor: records the mission for the demo and the experiments (progress lines,
# summary, metrics JSON, CSV for plots). Pure metrics library + component glue.
add_library(hyfcq_metrics src/tracking_metrics.cpp)
target_include_directories(hyfcq_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_metrics PUBLIC hyfcq_common Eigen3::Eigen)  # never DDS
hyfcq_add_gtest(NAME metrics_test SOURCES test/tracking_metrics_test.cpp LIBS hyfcq_metrics)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
