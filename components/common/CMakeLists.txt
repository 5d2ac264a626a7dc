# hyfcq_common: geometry, trajectory and scenario types shared by the pure libraries.
hyfcq_add_library(NAME hyfcq_common
  SOURCES src/bspline.cpp src/mission_state.cpp src/odometry_gate.cpp src/scenario.cpp
  LIBS Eigen3::Eigen yaml-cpp)

hyfcq_add_gtest(NAME common_bspline_test SOURCES test/bspline_test.cpp LIBS hyfcq_common)
hyfcq_add_gtest(NAME common_mission_state_test SOURCES test/mission_state_test.cpp LIBS hyfcq_common)
hyfcq_add_gtest(NAME common_odometry_gate_test SOURCES test/odometry_gate_test.cpp LIBS hyfcq_common)
hyfcq_add_gtest(NAME common_scenario_test SOURCES test/scenario_test.cpp LIBS hyfcq_common)

# The shared library layer: libraries that several components use. A component includes
# these and never another component's headers (tests/architecture/check_layers.cmake enforces it).
add_subdirectory(map)
add_subdirectory(metrics)
add_subdirectory(px4)

if(HYFCQ_WITH_DDS)
  add_subdirectory(dds)
endif()
