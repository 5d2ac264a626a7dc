# ground_tracker component: DDS glue around hyfcq_ground_tracker (plugin + bin/hyfcq-ground_tracker).
hyfcq_add_component(NAME ground_tracker SOURCES ground_tracker_component.cpp
  LIBS hyfcq_ground_tracker hyfcq_tracker_shell)

# Bus tests in lockstep Containers (participants inside a private network namespace).
hyfcq_add_gtest(NAME ground_tracker_bus_test NETNS SOURCES test/ground_tracker_bus_test.cpp
  LIBS -Wl,--no-as-needed hyfcq_component_ground_tracker -Wl,--as-needed
       hyfcq_ground_tracker hyfcq_msg_conversions hyfcq_tracker_bus_harness)
