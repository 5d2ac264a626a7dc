# vehicle_sim's `profile` parameter end to end (child `hyfcq run` processes).
hyfcq_add_gtest(NAME sim_profile_cli_test NETNS TIMEOUT 300 SOURCES profile_cli_test.cpp
                LIBS hyfcq_vehicle_sim yaml-cpp)
add_dependencies(sim_profile_cli_test hyfcq hyfcq_component_vehicle_sim)
