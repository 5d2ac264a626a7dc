# Integration, multi-process, mission and fault tests (all in private network namespaces).
hyfcq_add_gtest(NAME runtime_process_test NETNS TIMEOUT 300 SOURCES runtime/process_test.cpp
                LIBS hyfcq_runtime)
target_include_directories(runtime_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(runtime_process_test hyfcq hyfcq-talker hyfcq-listener hyfcq-heartbeat
                 hyfcq-crasher hyfcq-pong)
if(TARGET hyfcq_introspection)
  hyfcq_add_gtest(NAME cli_topic_test NETNS TIMEOUT 300 SOURCES cli/topic_test.cpp LIBS hyfcq_runtime)
  target_include_directories(cli_topic_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(cli_topic_test hyfcq hyfcq-talker)
endif()

# Packet capture: the default transport sends nothing off loopback (with a positive control).
add_test(NAME runtime_loopback_only_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/loopback_only_test.sh ${CMAKE_BINARY_DIR}/bin)
hyfcq_next_domain_id(leak_domain)
set_tests_properties(runtime_loopback_only_test PROPERTIES LABELS netns TIMEOUT 120
                     ENVIRONMENT "HYFCQ_DOMAIN_ID=${leak_domain}")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/record/CMakeLists.txt)
  add_subdirectory(record)
endif()
