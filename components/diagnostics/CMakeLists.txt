# Diagnostic components: talker/listener (like ROS 2's demo nodes), pong (latency
# benchmark), heartbeat (liveliness), crasher (launcher restart tests).
if(NOT HYFCQ_WITH_DDS)
  return()
endif()
hyfcq_add_component(NAME talker SOURCES talker.cpp)
hyfcq_add_component(NAME listener SOURCES listener.cpp)
hyfcq_add_component(NAME pong SOURCES pong.cpp)
hyfcq_add_component(NAME heartbeat SOURCES heartbeat.cpp)
hyfcq_add_component(NAME crasher SOURCES crasher.cpp)
