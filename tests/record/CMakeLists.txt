# Tests of hyfcq record / replay / bag against live processes (private network namespace). Each
# links the recorder's helpers and runs the hyfcq binary (and DEPENDS) as child processes.
function(hyfcq_add_record_test name timeout_s)
  cmake_parse_arguments(ARG "SERIAL" "" "DEPENDS" ${ARGN})
  hyfcq_add_gtest(NAME ${name} NETNS TIMEOUT ${timeout_s}
                  SOURCES ${name}.cpp ${CMAKE_SOURCE_DIR}/runtime/cli/record_util.cpp
                  LIBS hyfcq_topics hyfcq_mcap hyfcq_introspection)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/runtime/cli ${CMAKE_SOURCE_DIR}/tests)
  add_dependencies(${name} hyfcq ${ARG_DEPENDS})
  # Best-effort samples at 2x real time: a second test on the two cores could cost samples.
  if(ARG_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

# hyfcq record / replay / bag against a talker.
hyfcq_add_record_test(record_test 300 DEPENDS hyfcq-talker)
# The same against a real mission: config/systems/sim.yaml + viz through `hyfcq run`, two
# recorders (one SIGKILLed mid-run) and a raw reader in the test; about 20 s.
hyfcq_add_record_test(mission_record_test 400 SERIAL)
# Issue 15: an exploration run (empty map, depth camera, a box that appears) recorded: the map
# and the viz map cloud grow in the file; about 15 s.
hyfcq_add_record_test(explore_record_test 300 SERIAL)
