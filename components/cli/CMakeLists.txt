# The hyfcq executable: the runtime's CLI framework and verbs (runtime/cli) plus hyfcq's own
# verbs: bench (ping-pong with the pong component), experiment (the paper's experiments),
# faults (fault campaigns over deployments).
add_executable(hyfcq main.cpp bench.cpp experiment.cpp faults.cpp fault_judge.cpp)
target_link_libraries(hyfcq PRIVATE hyfcq_cli hyfcq_topics hyfcq_msg_conversions hyfcq_metrics)
# Recorder throughput benchmark (not a test): bin/record_throughput.
add_executable(record_throughput record_throughput.cpp)
target_link_libraries(record_throughput PRIVATE hyfcq_topics hyfcq_mcap CLI11::CLI11)
# The fault-campaign judge alone (pure: no DDS, no processes).
hyfcq_add_gtest(NAME faults_judge_test SOURCES test/fault_judge_test.cpp fault_judge.cpp
  LIBS hyfcq_common)
target_include_directories(faults_judge_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
