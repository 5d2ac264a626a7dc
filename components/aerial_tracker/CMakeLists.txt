# hyfcq_aerial_tracker: px4ctrl-style aerial tracking law with an online thrust map
# (Sect. V-B). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_aerial_tracker
  SOURCES src/aerial_controller.cpp src/thrust_estimator.cpp src/latency_compensation.cpp
    src/liftoff_spool.cpp
  LIBS hyfcq_common Eigen3::Eigen  # never DDS
  TESTS aerial_control_test test/aerial_control_test.cpp
    aerial_liftoff_spool_test test/liftoff_spool_test.cpp
    aerial_latency_compensation_test test/latency_compensation_test.cpp)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
