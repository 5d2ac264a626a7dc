# DDS-Security (issue 9): keystore/enclave checks, secure processes, the secure mission.
# Every test makes a fresh keystore in a temporary directory.
hyfcq_add_gtest(NAME security_keystore_test TIMEOUT 120 SOURCES keystore_test.cpp LIBS hyfcq_runtime)
hyfcq_add_gtest(NAME security_dds_test NETNS TIMEOUT 300 SOURCES secure_dds_test.cpp LIBS hyfcq_runtime)
add_dependencies(security_dds_test hyfcq hyfcq-talker hyfcq-listener hyfcq-mode_manager
                 hyfcq-actuator_bridge)
# Several secure processes with handshakes and waits in real time: run alone.
set_tests_properties(security_dds_test PROPERTIES RUN_SERIAL TRUE)
hyfcq_add_gtest(NAME security_mission_test NETNS TIMEOUT 300 SOURCES secure_mission_test.cpp)
# Nine real-time processes with encryption: do not share the two cores with other tests.
set_tests_properties(security_mission_test PROPERTIES RUN_SERIAL TRUE)
add_dependencies(security_mission_test hyfcq ${HYFCQ_MISSION_EXECUTABLES})
