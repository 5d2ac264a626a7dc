# hyfcq_msg_conversions: IDL message <-> Eigen / trajectory conversions for component glue.
hyfcq_add_library(NAME hyfcq_msg_conversions SOURCES src/msg_conversions.cpp LIBS hyfcq_common hyfcq_msgs)

# hyfcq_tracker_shell: the component shell of the ground and aerial trackers (tracker_shell.hpp).
add_library(hyfcq_tracker_shell src/tracker_shell.cpp)
target_link_libraries(hyfcq_tracker_shell PUBLIC hyfcq_msg_conversions hyfcq_topics hyfcq_runtime)

# hyfcq_tracker_bus_harness: the set-up of the trackers' bus tests (tracker_bus_harness.hpp).
if(HYFCQ_BUILD_TESTS)
  add_library(hyfcq_tracker_bus_harness INTERFACE)
  target_include_directories(hyfcq_tracker_bus_harness INTERFACE
    ${CMAKE_CURRENT_SOURCE_DIR}/test/include)
  target_link_libraries(hyfcq_tracker_bus_harness INTERFACE hyfcq_topics hyfcq_runtime GTest::gtest)
endif()
