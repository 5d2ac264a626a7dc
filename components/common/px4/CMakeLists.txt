# hyfcq_px4 (shared library layer): PX4's uORB message types as plain structs (px4_msgs v1.14
# fields) and the NED/FRD <-> ENU/FLU frame conversions, used by the actuator bridge and by
# vehicle_sim's PX4 emulation. Pure library: no DDS headers.
hyfcq_add_library(NAME hyfcq_px4 SOURCES src/frames.cpp LIBS Eigen3::Eigen)
hyfcq_add_gtest(NAME px4_frames_test SOURCES test/frames_test.cpp LIBS hyfcq_px4)
