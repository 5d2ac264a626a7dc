# hyfcq record / replay / bag against live processes (private network namespace).
hyfcq_add_gtest(NAME record_test NETNS TIMEOUT 300
                SOURCES record_test.cpp ${CMAKE_SOURCE_DIR}/runtime/cli/record_util.cpp
                LIBS hyfcq_topics hyfcq_mcap hyfcq_introspection)
target_include_directories(record_test PRIVATE ${CMAKE_SOURCE_DIR}/runtime/cli ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(record_test hyfcq hyfcq-talker)

# The same against a real mission: config/systems/sim.yaml + viz through `hyfcq run`, two
# recorders (one SIGKILLed mid-run) and a raw reader in the test; about 20 s.
hyfcq_add_gtest(NAME mission_record_test NETNS TIMEOUT 400
                SOURCES mission_record_test.cpp ${CMAKE_SOURCE_DIR}/runtime/cli/record_util.cpp
                LIBS hyfcq_topics hyfcq_mcap hyfcq_introspection)
target_include_directories(mission_record_test PRIVATE ${CMAKE_SOURCE_DIR}/runtime/cli ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(mission_record_test hyfcq)
# Best-effort samples at 2x real time: a second test on the two cores could cost samples.
set_tests_properties(mission_record_test PROPERTIES RUN_SERIAL TRUE)

# Issue 15: an exploration run (empty map, depth camera, a box that appears) recorded: the map
# and the viz map cloud grow in the file; about 15 s.
hyfcq_add_gtest(NAME explore_record_test NETNS TIMEOUT 300
                SOURCES explore_record_test.cpp ${CMAKE_SOURCE_DIR}/runtime/cli/record_util.cpp
                LIBS hyfcq_topics hyfcq_mcap hyfcq_introspection)
target_include_directories(explore_record_test PRIVATE ${CMAKE_SOURCE_DIR}/runtime/cli ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(explore_record_test hyfcq)
set_tests_properties(explore_record_test PROPERTIES RUN_SERIAL TRUE)
