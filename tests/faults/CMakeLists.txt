# Fault tests of the whole stack (issue 8): composed lockstep missions of config/systems/sim.yaml
# under seeded fault hooks, component freezes and bad inputs. Campaign as data:
# config/faults/ci.yaml.
hyfcq_add_gtest(NAME fault_test NETNS TIMEOUT 600 SOURCES fault_test.cpp LIBS hyfcq_topics
                hyfcq_common)
add_dependencies(fault_test hyfcq_component_vehicle_sim hyfcq_component_actuator_bridge
  hyfcq_component_mapper hyfcq_component_hybrid_planner hyfcq_component_mode_manager
  hyfcq_component_ground_tracker hyfcq_component_aerial_tracker
  hyfcq_component_goal_sequencer hyfcq_component_mission_monitor)

# Process faults through the launcher (issue 8, behaviours 1-5 and 9): `hyfcq faults run` on
# config/faults/process_ci.yaml, one real-time multi-process deployment per test (~3-4 min in
# all). Nine processes each: do not share the two cores with other tests.
hyfcq_add_gtest(NAME process_fault_test NETNS TIMEOUT 900 SOURCES process_fault_test.cpp
  LIBS yaml-cpp)
target_include_directories(process_fault_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(process_fault_test PROPERTIES RUN_SERIAL TRUE)
add_dependencies(process_fault_test hyfcq hyfcq-vehicle_sim hyfcq-actuator_bridge
  hyfcq-mapper hyfcq-hybrid_planner hyfcq-mode_manager hyfcq-ground_tracker
  hyfcq-aerial_tracker hyfcq-goal_sequencer hyfcq-mission_monitor)
