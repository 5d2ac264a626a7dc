/// @file Simulated seconds per wall second of VehicleSim: 1 kHz dynamics, odometry at 100 Hz,
/// IMU at 200 Hz, with and without the depth camera at 30 Hz. Reported as the "sim_x_realtime"
/// counter. The camera runs in scene 2 (13 obstacles), looking at the dividing wall.
#include <benchmark/benchmark.h>

#include "hyfcq/vehicle_sim/vehicle_sim.hpp"

namespace {

using hyfcq::vehicle_sim::VehicleSim;
using hyfcq::vehicle_sim::VehicleSimConfig;

constexpr int64_t kMs = 1000000;
constexpr double kSimSecondsPerIteration = 1.0;

hyfcq::Scenario bench_scene() {
  // Inline copy of the scene-2 layout so the benchmark needs no files.
  hyfcq::Scenario s;
  s.name = "bench";
  s.bounds_min_m = Eigen::Vector3d(-1.0, -4.0, 0.0);
  s.bounds_max_m = Eigen::Vector3d(13.0, 4.0, 3.0);
  const auto add = [&s](Eigen::Vector3d c, Eigen::Vector3d size) {
    hyfcq::BoxObstacle b;
    b.min_corner_m = c - 0.5 * size;
    b.max_corner_m = c + 0.5 * size;
    s.boxes.push_back(b);
  };
  add({6.0, 0.0, 0.6}, {14.0, 0.3, 1.2});
  const double blocks[][2] = {{2.5, 2.0},  {4.5, 3.2},  {5.0, 1.0},  {7.5, 2.4},
                              {9.5, 1.0},  {9.8, 3.3},  {2.0, -1.2}, {3.5, -3.0},
                              {5.5, -2.0}, {8.0, -1.0}, {8.3, -3.2}, {10.0, -2.2}};
  for (const auto& b : blocks) add({b[0], b[1], 0.3}, {0.6, 1.0, 0.6});
  s.start.position_m = Eigen::Vector3d(1.0, 1.0, 0.0);
  s.start.yaw_rad = 1.2;  // looking at blocks and the wall's side
  return s;
}

void run_bench(benchmark::State& state, bool camera, int width, int height) {
  VehicleSimConfig config;
  config.camera.enabled = camera;
  config.camera.width_px = width;
  config.camera.height_px = height;
  VehicleSim sim(config, bench_scene());
  hyfcq::vehicle_sim::RatesSetpointIn sp;
  sp.thrust_body[2] = -0.05f;  // crawl slowly with a gentle turn
  sp.yaw_radps = 0.1f;
  size_t points = 0;
  for (auto _ : state) {
    const int64_t end = sim.now_ns() + static_cast<int64_t>(kSimSecondsPerIteration * 1e9);
    while (sim.now_ns() < end) {
      sim.on_offboard_control_mode({});
      sim.on_rates_setpoint(sp);
      sim.step_to(sim.now_ns() + 10 * kMs);
      benchmark::DoNotOptimize(sim.take_odometry());
      benchmark::DoNotOptimize(sim.take_imu());
      for (const auto& f : sim.take_depth_frames()) points += f.points_world_m.size();
    }
  }
  state.counters["sim_x_realtime"] =
      benchmark::Counter(kSimSecondsPerIteration * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["points_per_frame"] =
      camera ? static_cast<double>(points) / (30.0 * state.iterations()) : 0.0;
}

void BM_SimNoCamera(benchmark::State& state) { run_bench(state, false, 0, 0); }
void BM_SimCamera160x120(benchmark::State& state) { run_bench(state, true, 160, 120); }
void BM_SimCamera320x240(benchmark::State& state) { run_bench(state, true, 320, 240); }
void BM_SimCamera640x480(benchmark::State& state) { run_bench(state, true, 640, 480); }

BENCHMARK(BM_SimNoCamera)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimCamera160x120)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimCamera320x240)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimCamera640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
