# hyfcq_viz: occupied voxels -> few display boxes. Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_viz SOURCES src/voxel_boxes.cpp LIBS Eigen3::Eigen)  # never DDS

hyfcq_add_gtest(NAME viz_geometry_test SOURCES test/voxel_boxes_test.cpp LIBS hyfcq_viz)

# viz: publishes Foxglove's own schemas (foxglove::SceneUpdate, PointCloud, PoseInFrame,
# FrameTransform) from the trajectory, odometry (or sim ground truth) and the map, so a
# recording opened in Foxglove shows robot, map and plan in the 3D panel. DDS glue only.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
