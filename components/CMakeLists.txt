# Components: each directory holds a pure library (no DDS headers) and, when HYFCQ_WITH_DDS
# is on, the thin component glue built as plugin + standalone executable.
set(HYFCQ_COMPONENT_DIRS mapper hybrid_planner ground_tracker aerial_tracker mode_manager
    vehicle_sim actuator_bridge viz diagnostics mission_monitor experiments)
set(HYFCQ_SKIP_COMPONENTS "" CACHE STRING
    "Component directories not to build (developer option; needs HYFCQ_BUILD_TESTS=OFF)")
foreach(dir ${HYFCQ_SKIP_COMPONENTS})
  if(NOT dir IN_LIST HYFCQ_COMPONENT_DIRS)
    message(FATAL_ERROR "HYFCQ_SKIP_COMPONENTS: '${dir}' is none of the component directories "
                        "(${HYFCQ_COMPONENT_DIRS})")
  endif()
endforeach()
if(HYFCQ_SKIP_COMPONENTS AND HYFCQ_BUILD_TESTS)
  message(FATAL_ERROR "HYFCQ_SKIP_COMPONENTS (${HYFCQ_SKIP_COMPONENTS}) leaves out components "
                      "that the bus, mission and fault tests need: configure with "
                      "-DHYFCQ_BUILD_TESTS=OFF as well")
endif()
add_subdirectory(common)
if(HYFCQ_WITH_DDS)
  add_subdirectory(topics)  # before the components: hyfcq_add_component links it
  add_subdirectory(cli)
endif()
foreach(dir ${HYFCQ_COMPONENT_DIRS})
  if(NOT dir IN_LIST HYFCQ_SKIP_COMPONENTS)
    add_subdirectory(${dir})
  endif()
endforeach()
