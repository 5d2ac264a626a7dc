# vehicle_sim: stands in for PX4 + the HyFCQ + its depth camera.
# hyfcq_vehicle_sim is pure (no DDS headers, ever); the DDS glue goes to component/.
hyfcq_add_library(NAME hyfcq_vehicle_sim
  SOURCES src/flight_dynamics.cpp src/crawl_model.cpp src/morph_model.cpp src/px4_emulator.cpp
           src/sensors.cpp src/vehicle_sim.cpp src/vehicle_profile.cpp src/wind_model.cpp
  LIBS hyfcq_common Eigen3::Eigen
  TESTS sim_flight_test test/flight_test.cpp
    sim_crawl_test test/crawl_test.cpp
    sim_px4_test test/px4_test.cpp
    sim_sensors_test test/sensors_test.cpp
    sim_vehicle_test test/vehicle_sim_test.cpp
    sim_profile_test test/profile_test.cpp
    sim_effects_test test/effects_test.cpp
    sim_xoshiro_test test/xoshiro_test.cpp
  BENCHMARKS sim_bench bench/sim_bench.cpp)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
