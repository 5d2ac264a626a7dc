# hyfcq record / replay / bag against live processes (private network namespace).
if(TARGET hyfcq_mcap AND TARGET hyfcq_introspection)
  hyfcq_add_gtest(NAME record_test NETNS TIMEOUT 300
                  SOURCES record_test.cpp ${CMAKE_SOURCE_DIR}/runtime/cli/record_util.cpp
                  LIBS hyfcq_runtime hyfcq_mcap hyfcq_introspection)
  if(TARGET record_test)
    target_include_directories(record_test PRIVATE ${CMAKE_SOURCE_DIR}/runtime/cli ${CMAKE_SOURCE_DIR}/tests)
    add_dependencies(record_test hyfcq hyfcq-talker)
  endif()
endif()
