# vehicle_sim: stands in for PX4 + the HyFCQ + its depth camera.
# hyfcq_vehicle_sim is pure (no DDS headers, ever); the DDS glue goes to component/.
hyfcq_add_library(NAME hyfcq_vehicle_sim
  SOURCES src/flight_dynamics.cpp src/crawl_model.cpp src/morph_model.cpp src/px4_emulator.cpp
           src/sensors.cpp src/vehicle_sim.cpp src/vehicle_profile.cpp src/wind_model.cpp
  LIBS hyfcq_common Eigen3::Eigen)

hyfcq_add_gtest(NAME sim_flight_test SOURCES test/flight_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_crawl_test SOURCES test/crawl_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_px4_test SOURCES test/px4_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_sensors_test SOURCES test/sensors_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_vehicle_test SOURCES test/vehicle_sim_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_profile_test SOURCES test/profile_test.cpp LIBS hyfcq_vehicle_sim)
hyfcq_add_gtest(NAME sim_effects_test SOURCES test/effects_test.cpp LIBS hyfcq_vehicle_sim)

hyfcq_add_benchmark(NAME sim_bench SOURCES bench/sim_bench.cpp LIBS hyfcq_vehicle_sim)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
