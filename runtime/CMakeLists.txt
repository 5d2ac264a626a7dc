# The component runtime: participant factory, topic table, executors, clock, parameters,
# logging, fault hooks, component registry, container and launcher; plus the hyfcq CLI.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/introspection/CMakeLists.txt AND NOT HYFCQ_SKIP_INTROSPECTION)
  add_subdirectory(introspection)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
  # DDS-Security keystores (openssl tool, no DDS headers), used by the participant.
  target_sources(hyfcq_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/security.cpp)
endif()
