# `hyfcq experiment` end to end (a child process composing lockstep Containers).
hyfcq_add_gtest(NAME experiment_cli_test NETNS TIMEOUT 600 SOURCES experiment_cli_test.cpp
                LIBS yaml-cpp)
target_include_directories(experiment_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(experiment_cli_test hyfcq hyfcq_component_vehicle_sim
  hyfcq_component_actuator_bridge hyfcq_component_ground_tracker
  hyfcq_component_reference_player hyfcq_component_tracking_recorder)
