# hyfcq_aerial_tracker: px4ctrl-style aerial tracking law with an online thrust map
# (Sect. V-B). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_aerial_tracker
  SOURCES src/aerial_controller.cpp src/thrust_estimator.cpp src/latency_compensation.cpp
    src/liftoff_spool.cpp
  LIBS hyfcq_common Eigen3::Eigen)  # never DDS

hyfcq_add_gtest(NAME aerial_control_test SOURCES test/aerial_control_test.cpp
  LIBS hyfcq_aerial_tracker)
hyfcq_add_gtest(NAME aerial_liftoff_spool_test SOURCES test/liftoff_spool_test.cpp
  LIBS hyfcq_aerial_tracker)
hyfcq_add_gtest(NAME aerial_latency_compensation_test SOURCES test/latency_compensation_test.cpp
  LIBS hyfcq_aerial_tracker)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
