# hyfcq_ground_tracker: the paper's terrestrial tracking law (Sect. V-A). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_ground_tracker
  SOURCES src/ground_controller.cpp src/speed_map_estimator.cpp src/adaptive_ground_controller.cpp
           src/turn_governor.cpp
  LIBS hyfcq_common Eigen3::Eigen)  # never DDS

hyfcq_add_gtest(NAME ground_control_test SOURCES test/ground_control_test.cpp
  LIBS hyfcq_ground_tracker)
hyfcq_add_gtest(NAME ground_control_improved_test SOURCES test/improved_control_test.cpp
  LIBS hyfcq_ground_tracker)
hyfcq_add_gtest(NAME ground_control_turn_governor_test SOURCES test/turn_governor_test.cpp
  LIBS hyfcq_ground_tracker)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
