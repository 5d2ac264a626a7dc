# actuator_bridge: the only component that talks to PX4 (offboard rules, commands, status; the
# message types and frames are the shared hyfcq_px4), plus the morph servo on a PCA9685.
# hyfcq_actuator_bridge is pure (no DDS headers);
# the DDS glue lives in component/ and is built only with HYFCQ_WITH_DDS.
hyfcq_add_library(NAME hyfcq_actuator_bridge
  SOURCES src/command_gate.cpp src/offboard_sequencer.cpp src/linux_i2c_bus.cpp src/pca9685.cpp
           src/morph_servo.cpp src/command_limiter.cpp src/airborne_detector.cpp
           src/px4_link_check.cpp
  LIBS hyfcq_common hyfcq_px4 Eigen3::Eigen)

hyfcq_add_gtest(NAME bridge_command_gate_test SOURCES test/command_gate_test.cpp
  LIBS hyfcq_actuator_bridge)
hyfcq_add_gtest(NAME bridge_offboard_sequencer_test SOURCES test/offboard_sequencer_test.cpp
  LIBS hyfcq_actuator_bridge)
hyfcq_add_gtest(NAME bridge_servo_test SOURCES test/servo_test.cpp LIBS hyfcq_actuator_bridge)
hyfcq_add_gtest(NAME bridge_safety_test SOURCES test/safety_test.cpp LIBS hyfcq_actuator_bridge)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
