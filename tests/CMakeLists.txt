# Integration, multi-process, mission and fault tests (all in private network namespaces).
hyfcq_add_gtest(NAME runtime_process_test NETNS TIMEOUT 300 SOURCES runtime/process_test.cpp
                LIBS hyfcq_topics)
target_include_directories(runtime_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(runtime_process_test hyfcq hyfcq-talker hyfcq-listener hyfcq-heartbeat
                 hyfcq-crasher hyfcq-pong)
hyfcq_add_gtest(NAME cli_topic_test NETNS TIMEOUT 300 SOURCES cli/topic_test.cpp LIBS hyfcq_runtime)
target_include_directories(cli_topic_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(cli_topic_test hyfcq hyfcq-talker)

# Architecture: the runtime defines no topic (`grep -rl PubSubTypes runtime/` finds nothing).
add_test(NAME runtime_knows_no_topic
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/runtime_knows_no_topic.cmake)

# Layering (README "Architecture"): no component includes another component's header.
add_test(NAME layers_check COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)

# Packet capture: the default transport sends nothing off loopback (with a positive control).
add_test(NAME runtime_loopback_only_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/loopback_only_test.sh ${CMAKE_BINARY_DIR}/bin)
hyfcq_next_domain_id(leak_domain)
set_tests_properties(runtime_loopback_only_test PROPERTIES LABELS netns TIMEOUT 120
                     ENVIRONMENT "HYFCQ_DOMAIN_ID=${leak_domain}")
add_subdirectory(record)

# Composed lockstep missions of the full stack.
hyfcq_add_gtest(NAME mission_test NETNS TIMEOUT 600 SOURCES mission/mission_test.cpp
  LIBS hyfcq_topics hyfcq_msg_conversions)
add_dependencies(mission_test hyfcq_component_vehicle_sim hyfcq_component_actuator_bridge
  hyfcq_component_mapper hyfcq_component_hybrid_planner hyfcq_component_mode_manager
  hyfcq_component_ground_tracker hyfcq_component_aerial_tracker hyfcq_component_goal_sequencer
  hyfcq_component_mission_monitor)
hyfcq_add_gtest(NAME launch_mission_test NETNS TIMEOUT 300 SOURCES mission/launch_mission_test.cpp)
target_include_directories(launch_mission_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Nine real-time processes: do not share the two cores with other tests.
set_tests_properties(launch_mission_test PROPERTIES RUN_SERIAL TRUE)
add_dependencies(launch_mission_test hyfcq hyfcq-vehicle_sim hyfcq-actuator_bridge hyfcq-mapper
  hyfcq-hybrid_planner hyfcq-mode_manager hyfcq-ground_tracker hyfcq-aerial_tracker
  hyfcq-goal_sequencer hyfcq-mission_monitor)
add_subdirectory(experiments)
add_subdirectory(faults)
add_subdirectory(security)
add_subdirectory(sim)
# Operator mistakes and bad input (issue 20): table-driven CLI cases and safe defaults.
hyfcq_add_gtest(NAME cli_operator_test NETNS TIMEOUT 400 SOURCES cli/operator_test.cpp
                LIBS hyfcq_runtime hyfcq_mcap)
target_include_directories(cli_operator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# hyfcq-talker, and config/systems/sim.yaml (built from another working directory).
add_dependencies(cli_operator_test hyfcq hyfcq-talker hyfcq_component_vehicle_sim
  hyfcq_component_actuator_bridge hyfcq_component_mapper hyfcq_component_hybrid_planner
  hyfcq_component_mode_manager hyfcq_component_ground_tracker hyfcq_component_aerial_tracker
  hyfcq_component_goal_sequencer hyfcq_component_mission_monitor)
