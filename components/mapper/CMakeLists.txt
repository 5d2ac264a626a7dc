# hyfcq_map: occupancy (OctoMap), point-cloud preprocessing, PCD I/O and the ESDF used by the
# planner. Pure library: no DDS headers. PCL is used privately by two sources only
# (src/preprocess.cpp, src/pcd_io.cpp) and never appears in a public header.
find_package(octomap REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters)

add_library(hyfcq_map
  src/occupancy_map.cpp
  src/octomap_binary.cpp
  src/esdf_map.cpp
  src/map_file.cpp
  src/preprocess.cpp
  src/pcd_io.cpp
)
target_include_directories(hyfcq_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(hyfcq_map SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(hyfcq_map PUBLIC Eigen3::Eigen ${OCTOMAP_LIBRARIES})

# PCL is a private dependency; only src/preprocess.cpp and src/pcd_io.cpp include its headers.
target_link_libraries(hyfcq_map PRIVATE ${PCL_LIBRARIES})

# Tool: scenario YAML -> obstacle PCD.
add_executable(hyfcq-scene2pcd tools/scene_to_pcd.cpp)
target_link_libraries(hyfcq-scene2pcd PRIVATE hyfcq_map hyfcq_common)

hyfcq_add_gtest(NAME map_esdf_test SOURCES test/esdf_map_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_occupancy_test SOURCES test/occupancy_map_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_io_test SOURCES test/map_io_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_preprocess_test SOURCES test/preprocess_test.cpp LIBS hyfcq_map)

hyfcq_add_benchmark(NAME map_bench SOURCES bench/map_bench.cpp LIBS hyfcq_map)

# DDS glue (later) lives in component/ and is built only with the runtime.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
