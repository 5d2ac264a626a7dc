# actuator_bridge component: DDS glue around hyfcq_actuator_bridge (PX4 uXRCE-DDS topics, morph
# servo backends `sim` and `pca9685`).
hyfcq_add_component(NAME actuator_bridge SOURCES actuator_bridge_component.cpp
  LIBS hyfcq_actuator_bridge hyfcq_msg_conversions)
# px4_check: bring-up check of the live PX4 link (hyfcq-px4_check).
hyfcq_add_component(NAME px4_check SOURCES px4_check_component.cpp LIBS hyfcq_actuator_bridge)

# Bus test: vehicle_sim + actuator_bridge composed in a lockstep container (plugins loaded
# from lib/), with a scripted tracker. Runs in a private network namespace.
if(HYFCQ_BUILD_TESTS)
  hyfcq_add_gtest(NAME bridge_sim_bus_test NETNS SOURCES test/bridge_sim_bus_test.cpp
    LIBS hyfcq_topics hyfcq_msg_conversions hyfcq_px4 TIMEOUT 300)
  add_dependencies(bridge_sim_bus_test hyfcq_component_actuator_bridge
    hyfcq_component_vehicle_sim hyfcq_component_px4_check)
  target_compile_definitions(bridge_sim_bus_test PRIVATE
    HYFCQ_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
