# Fault tests of the whole stack (issue 8): composed lockstep missions of config/systems/sim.yaml
# under seeded fault hooks, component freezes and bad inputs. Campaign as data:
# config/faults/ci.yaml.
hyfcq_add_gtest(NAME fault_test NETNS TIMEOUT 600 SOURCES fault_test.cpp LIBS hyfcq_topics
                hyfcq_common)
add_dependencies(fault_test ${HYFCQ_MISSION_PLUGINS})

# Process faults through the launcher (issue 8, behaviours 1-5 and 9): `hyfcq faults run` on
# config/faults/process_ci.yaml, one real-time multi-process deployment per test (~3-4 min in
# all). Nine processes each: do not share the two cores with other tests.
hyfcq_add_gtest(NAME process_fault_test NETNS TIMEOUT 900 SOURCES process_fault_test.cpp
  LIBS yaml-cpp)
set_tests_properties(process_fault_test PROPERTIES RUN_SERIAL TRUE)
add_dependencies(process_fault_test hyfcq ${HYFCQ_MISSION_EXECUTABLES})
