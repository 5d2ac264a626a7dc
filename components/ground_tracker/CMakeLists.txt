# hyfcq_ground_tracker: the paper's terrestrial tracking law (Sect. V-A). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_ground_tracker
  SOURCES src/ground_controller.cpp src/speed_map_estimator.cpp src/adaptive_ground_controller.cpp
           src/turn_governor.cpp
  LIBS hyfcq_common Eigen3::Eigen  # never DDS
  TESTS ground_control_test test/ground_control_test.cpp
    ground_control_improved_test test/improved_control_test.cpp
    ground_control_turn_governor_test test/turn_governor_test.cpp)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
