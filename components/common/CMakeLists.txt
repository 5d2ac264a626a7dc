# hyfcq_common: geometry, trajectory and scenario types shared by the pure libraries.
hyfcq_add_library(NAME hyfcq_common
  SOURCES src/bspline.cpp src/mission_state.cpp src/odometry_gate.cpp src/scenario.cpp
  LIBS Eigen3::Eigen yaml-cpp
  TESTS common_bspline_test test/bspline_test.cpp
    common_mission_state_test test/mission_state_test.cpp
    common_odometry_gate_test test/odometry_gate_test.cpp
    common_scenario_test test/scenario_test.cpp
    common_enum_names_test test/enum_names_test.cpp)

# The shared library layer: libraries that several components use. A component includes
# these and never another component's headers (tests/architecture/check_layers.cmake enforces it).
add_subdirectory(map)
add_subdirectory(metrics)
add_subdirectory(px4)

if(HYFCQ_WITH_DDS)
  add_subdirectory(dds)
endif()
