# The component runtime (a framework: it defines no topic): participant factory, topic registry,
# executors, clock, parameters, logging, fault hooks, component registry, container, launcher,
# child processes; introspection; the CLI framework and its generic verbs (cli/).
add_subdirectory(introspection)
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
# DDS-Security keystores (openssl tool, no DDS headers), used by the participant.
target_sources(hyfcq_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/security.cpp)
