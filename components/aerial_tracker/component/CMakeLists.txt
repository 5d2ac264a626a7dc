# aerial_tracker component: DDS glue around hyfcq_aerial_tracker (plugin + bin/hyfcq-aerial_tracker).
hyfcq_add_component(NAME aerial_tracker SOURCES aerial_tracker_component.cpp
  LIBS hyfcq_aerial_tracker hyfcq_tracker_shell)

# Bus tests in lockstep Containers (participants inside a private network namespace).
hyfcq_add_gtest(NAME aerial_tracker_bus_test NETNS SOURCES test/aerial_tracker_bus_test.cpp
  LIBS -Wl,--no-as-needed hyfcq_component_aerial_tracker -Wl,--as-needed
       hyfcq_aerial_tracker hyfcq_msg_conversions hyfcq_tracker_bus_harness)
