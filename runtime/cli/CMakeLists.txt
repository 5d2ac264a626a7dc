# hyfcq_cli: the command-line framework an application's executable is built from (cli.hpp:
# verb registry, run_cli) with the runtime's verbs: run, launch, topic, component, security,
# record, replay, bag. hyfcq's executable and verbs: components/cli.
add_library(hyfcq_cli STATIC cli_app.cpp cli_util.cpp topic.cpp security.cpp record.cpp record_util.cpp)
target_include_directories(hyfcq_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hyfcq_cli PUBLIC hyfcq_runtime CLI11::CLI11 PRIVATE hyfcq_introspection hyfcq_mcap)
