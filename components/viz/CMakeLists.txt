# viz: publishes Foxglove's own schemas (foxglove::SceneUpdate, PointCloud, PoseInFrame,
# FrameTransform) from the trajectory, odometry (or sim ground truth) and the map, so a
# recording opened in Foxglove shows robot, map and plan in the 3D panel. DDS glue only.
if(HYFCQ_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/component/CMakeLists.txt)
  add_subdirectory(component)
endif()
