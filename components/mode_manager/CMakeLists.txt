# hyfcq_mode_manager: the mode-manager state machine of Alg. 2 (Sect. V-C). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_mode_manager
  SOURCES src/mission_fsm.cpp src/manoeuvres.cpp
  LIBS hyfcq_common Eigen3::Eigen)  # never DDS

hyfcq_add_gtest(NAME mission_fsm_test SOURCES test/mission_fsm_test.cpp
  LIBS hyfcq_mode_manager)
hyfcq_add_gtest(NAME mission_manoeuvres_test SOURCES test/manoeuvres_test.cpp
  LIBS hyfcq_mode_manager)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
