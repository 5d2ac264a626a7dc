# hyfcq_msg_conversions: IDL message <-> Eigen / trajectory conversions for component glue.
add_library(hyfcq_msg_conversions src/msg_conversions.cpp)
target_include_directories(hyfcq_msg_conversions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_msg_conversions PUBLIC hyfcq_common hyfcq_msgs)

# hyfcq_tracker_shell: the component shell of the ground and aerial trackers (tracker_shell.hpp).
add_library(hyfcq_tracker_shell src/tracker_shell.cpp)
target_link_libraries(hyfcq_tracker_shell PUBLIC hyfcq_msg_conversions hyfcq_topics hyfcq_runtime)

