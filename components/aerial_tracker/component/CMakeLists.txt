# aerial_tracker component: DDS glue around hyfcq_aerial_control (plugin + bin/hyfcq-aerial_tracker).
hyfcq_add_component(NAME aerial_tracker SOURCES aerial_tracker.cpp
  LIBS hyfcq_aerial_control hyfcq_tracker_shell)

# Bus tests in lockstep Containers (participants inside a private network namespace).
hyfcq_add_gtest(NAME aerial_tracker_bus_test NETNS SOURCES aerial_tracker_bus_test.cpp
  LIBS -Wl,--no-as-needed hyfcq_component_aerial_tracker -Wl,--as-needed
       hyfcq_aerial_control hyfcq_msg_conversions hyfcq_tracker_bus_harness)
