# hyfcq_map (shared library layer): occupancy (OctoMap), point-cloud preprocessing, PCD I/O and
# the ESDF, used by the mapper, the planner, the mode manager and viz. Pure library: no DDS
# headers. PCL is used privately by one source only (src/pcd_io.cpp) and never appears in a
# public header.
find_package(octomap REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io)

hyfcq_add_library(NAME hyfcq_map
  SOURCES src/occupancy_map.cpp src/octomap_binary.cpp src/esdf_map.cpp src/map_file.cpp
           src/preprocess.cpp src/pcd_io.cpp
  LIBS Eigen3::Eigen ${OCTOMAP_LIBRARIES})
target_include_directories(hyfcq_map SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

# PCL is a private dependency; only src/pcd_io.cpp includes its headers.
target_link_libraries(hyfcq_map PRIVATE ${PCL_LIBRARIES})

hyfcq_add_gtest(NAME map_esdf_test SOURCES test/esdf_map_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_occupancy_test SOURCES test/occupancy_map_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_io_test SOURCES test/map_io_test.cpp LIBS hyfcq_map)
hyfcq_add_gtest(NAME map_preprocess_test SOURCES test/preprocess_test.cpp LIBS hyfcq_map)
