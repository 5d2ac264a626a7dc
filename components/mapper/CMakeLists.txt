# mapper: the mapping component (glue in component/) and its tools. The map library itself,
# hyfcq_map, is in the shared library layer (components/common/map): the planner, the mode
# manager and viz use it too.
# Tool: scenario YAML -> obstacle PCD.
add_executable(hyfcq-scene2pcd tools/scene_to_pcd.cpp)
target_link_libraries(hyfcq-scene2pcd PRIVATE hyfcq_map hyfcq_common)

hyfcq_add_benchmark(NAME map_bench SOURCES bench/map_bench.cpp LIBS hyfcq_map)

# DDS glue (later) lives in component/ and is built only with the runtime.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
