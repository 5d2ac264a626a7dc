# Integration, multi-process, mission and fault tests (all in private network namespaces).

# The components of the simulated mission (config/systems/sim.yaml, deploy/sim.yaml): the
# plugins its lockstep runs load and the executables of its multi-process deployments.
set(HYFCQ_MISSION_COMPONENTS vehicle_sim actuator_bridge mapper hybrid_planner mode_manager
    ground_tracker aerial_tracker goal_sequencer mission_monitor)
list(TRANSFORM HYFCQ_MISSION_COMPONENTS PREPEND hyfcq_component_ OUTPUT_VARIABLE HYFCQ_MISSION_PLUGINS)
list(TRANSFORM HYFCQ_MISSION_COMPONENTS PREPEND hyfcq- OUTPUT_VARIABLE HYFCQ_MISSION_EXECUTABLES)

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
# Names (README "Architecture"): folder = include path = namespace = library target.
add_test(NAME names_check COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_names.cmake)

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
add_dependencies(mission_test ${HYFCQ_MISSION_PLUGINS})
hyfcq_add_gtest(NAME launch_mission_test NETNS TIMEOUT 300 SOURCES mission/launch_mission_test.cpp)
target_include_directories(launch_mission_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Nine real-time processes: do not share the two cores with other tests.
set_tests_properties(launch_mission_test PROPERTIES RUN_SERIAL TRUE)
add_dependencies(launch_mission_test hyfcq ${HYFCQ_MISSION_EXECUTABLES})
add_subdirectory(experiments)
add_subdirectory(faults)
add_subdirectory(security)
add_subdirectory(sim)
# Operator mistakes and bad input (issue 20): table-driven CLI cases and safe defaults.
hyfcq_add_gtest(NAME cli_operator_test NETNS TIMEOUT 400 SOURCES cli/operator_test.cpp
                LIBS hyfcq_runtime hyfcq_mcap)
target_include_directories(cli_operator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# hyfcq-talker, and config/systems/sim.yaml (built from another working directory).
add_dependencies(cli_operator_test hyfcq hyfcq-talker ${HYFCQ_MISSION_PLUGINS})
