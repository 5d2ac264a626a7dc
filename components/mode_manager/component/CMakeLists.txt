# mode_manager component: DDS glue around hyfcq_mode_manager (Alg. 2). Plugin
# lib/libhyfcq_component_mode_manager.so and standalone bin/hyfcq-mode_manager.
hyfcq_add_component(NAME mode_manager SOURCES mode_manager_component.cpp
  LIBS hyfcq_mode_manager hyfcq_map hyfcq_msg_conversions)

# Bus tests: the real plugin with scripted planner / vehicle / morph components in a lockstep
# Container (participants inside a private network namespace).
hyfcq_add_gtest(NAME mode_manager_bus_test NETNS SOURCES test/mode_manager_bus_test.cpp
  LIBS -Wl,--no-as-needed hyfcq_component_mode_manager -Wl,--as-needed
       hyfcq_mode_manager hyfcq_map hyfcq_msg_conversions hyfcq_topics TIMEOUT 300)
