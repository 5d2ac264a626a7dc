# Runtime tests (no topic table: the runtime defines no topic). Unit tests create no
# participant. The runtime on hyfcq's generated types: components/topics/test.
hyfcq_add_gtest(NAME runtime_params_test SOURCES params_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_executor_test SOURCES executor_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_system_test SOURCES system_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_validate_test SOURCES validate_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_topic_registry_test SOURCES topic_registry_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_child_process_test SOURCES child_process_test.cpp LIBS hyfcq_runtime)
