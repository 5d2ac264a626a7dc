# `hyfcq experiment` end to end (a child process composing lockstep Containers): circle (whole
# run vs curve), a few cases of the held-out suite, the Table III ablation (1 run per row).
hyfcq_add_gtest(NAME experiment_cli_test NETNS TIMEOUT 900 SOURCES experiment_cli_test.cpp
                LIBS yaml-cpp)
add_dependencies(experiment_cli_test hyfcq ${HYFCQ_MISSION_PLUGINS}
  hyfcq_component_reference_player hyfcq_component_tracking_recorder)
