# hyfcq_mode_manager: the mode-manager state machine of Alg. 2 (Sect. V-C). Pure, no DDS headers.
hyfcq_add_library(NAME hyfcq_mode_manager
  SOURCES src/mission_fsm.cpp src/manoeuvres.cpp
  LIBS hyfcq_common Eigen3::Eigen  # never DDS
  TESTS mission_fsm_test test/mission_fsm_test.cpp
    mission_manoeuvres_test test/manoeuvres_test.cpp)

# DDS glue (plugin + executable) lives in component/ and is added when the runtime is built.
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
