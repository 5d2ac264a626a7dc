# Runtime tests. Unit tests create no participant; bus tests (NETNS) run in a private
# network namespace with a unique domain id.
hyfcq_add_gtest(NAME runtime_params_test SOURCES params_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_topics_test SOURCES topics_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_executor_test SOURCES executor_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_system_test SOURCES system_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_bus_test NETNS SOURCES bus_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME runtime_validate_test SOURCES validate_test.cpp LIBS hyfcq_runtime)
