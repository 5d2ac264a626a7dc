# Components: each directory holds a pure library (no DDS headers) and, when HYFCQ_WITH_DDS
# is on, the thin component glue built as plugin + standalone executable.
set(HYFCQ_COMPONENT_DIRS mapper hybrid_planner ground_tracker aerial_tracker mode_manager
    vehicle_sim actuator_bridge viz diagnostics mission_monitor experiments)
set(HYFCQ_SKIP_COMPONENTS "" CACHE STRING "Component directories not to build (developer option)")
add_subdirectory(common)
if(HYFCQ_WITH_DDS)
  add_subdirectory(topics)  # before the components: hyfcq_add_component links it
  add_subdirectory(cli)
endif()
foreach(dir ${HYFCQ_COMPONENT_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST HYFCQ_SKIP_COMPONENTS)
    add_subdirectory(${dir})
  endif()
endforeach()
