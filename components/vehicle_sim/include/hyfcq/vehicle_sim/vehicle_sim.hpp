#pragma once
/// @file VehicleSim: the whole simulated robot behind one time-stepped facade. It stands in
/// for PX4 + the HyFCQ + its depth camera: inputs are PX4 uXRCE-DDS messages (PX4 conventions)
/// and the servo command; outputs are ground truth, odometry, IMU, autopilot status, depth
/// frames and collision events. Pure library: the DDS glue lives in component/.
///
/// Usage (lockstep): apply the inputs received up to now, then step_to(t); drain the queues.
///   VehicleSim sim(config, load_scenario("config/scenarios/scene1_block_wall.yaml"));
///   sim.on_offboard_control_mode(ocm); sim.on_rates_setpoint(sp);
///   sim.step_to(t_ns);
///   for (const auto& odom : sim.take_odometry()) publish(odom);
#include <cstdint>
#include <optional>
#include <vector>

#include "hyfcq/common/scenario.hpp"
#include "hyfcq/vehicle_sim/crawl_model.hpp"
#include "hyfcq/vehicle_sim/flight_dynamics.hpp"
#include "hyfcq/vehicle_sim/morph_model.hpp"
#include "hyfcq/vehicle_sim/px4_emulator.hpp"
#include "hyfcq/vehicle_sim/sensors.hpp"
#include "hyfcq/vehicle_sim/sim_types.hpp"
#include "hyfcq/vehicle_sim/vehicle_config.hpp"
#include "hyfcq/vehicle_sim/wind_model.hpp"

namespace hyfcq::vehicle_sim {

class VehicleSim {
 public:
  /// Starts on the ground at scenario.start, at time start_time_ns, in config.morph.initial.
  /// @throws std::invalid_argument on an invalid configuration (e.g. dynamics rate < 500 Hz).
  VehicleSim(const VehicleSimConfig& config, Scenario scenario, int64_t start_time_ns = 0);

  /// Advances in fixed dynamics steps while now + step <= t_ns (never backwards).
  void step_to(int64_t t_ns);
  int64_t now_ns() const { return now_ns_; }
  int64_t step_ns() const { return step_ns_; }

  // ---- inputs (PX4 conventions), taking effect at now_ns()
  void on_offboard_control_mode(const OffboardControlModeIn& msg);
  void on_rates_setpoint(const RatesSetpointIn& msg);
  /// Handles the command and also queues its ack (take_command_acks).
  VehicleCommandAck on_vehicle_command(const VehicleCommandIn& cmd);
  /// Servo command; refused (false, counted) while airborne.
  bool on_servo_command(MorphConfiguration target);

  // ---- outputs
  const TruthState& truth() const { return truth_; }
  SimStatus status() const;
  const MorphStatus& morph() const { return morph_.status(); }
  /// Samples whose latency has elapsed, oldest first; the queues are emptied.
  std::vector<OdometrySample> take_odometry();
  std::vector<ImuSample> take_imu();
  std::vector<DepthFrame> take_depth_frames();
  std::vector<CollisionEvent> take_collisions();
  std::vector<TouchdownEvent> take_touchdowns();
  std::vector<VehicleCommandAck> take_command_acks();

  /// The world as it is now: the scenario's appearing boxes join its boxes at their at_s.
  const Scenario& scenario() const { return scenario_; }
  const VehicleSimConfig& config() const { return config_; }

  /// Test / scenario hook: places the vehicle at rest (airborne if z > 0, which needs the FLY
  /// configuration; the motors then start at hover throttle).
  void reset_pose(const Eigen::Vector3d& position_m, double yaw_rad,
                  MorphConfiguration configuration);

  /// Battery thrust factor at a time (1 at the start, linear to the end fraction).
  double battery_thrust_factor(int64_t t_ns) const;
  /// Per-motor thrust gains drawn from the seed (PX4 quad-x order 1..4; all 1 when off).
  const Eigen::Vector4d& motor_gains() const { return motor_gains_; }
  /// Flight disturbances of the current step (battery, motor spread, wind last drawn).
  const FlightEnvironment& flight_environment() const { return environment_; }

 private:
  void step_once();
  void sync_crawl_from_flight();
  void sync_flight_from_crawl(double dt_s, double throttle);
  void update_truth(const Eigen::Vector3d& acceleration_mps2, Locomotion locomotion);
  void check_collision(const Eigen::Vector3d& previous_position_m);
  /// Moves the appearing boxes whose time has come into the scenario's boxes.
  void update_appearing_boxes();
  void sample_sensors();

  VehicleSimConfig config_;
  Scenario scenario_;
  int64_t step_ns_;
  double step_s_;
  int64_t now_ns_;

  FlightDynamics flight_;
  CrawlModel crawl_;
  MorphModel morph_;
  Px4Emulator px4_;
  OdometrySensor odometry_;
  ImuSensor imu_;
  std::optional<DepthCamera> camera_;
  WindModel wind_;
  int64_t start_time_ns_;
  Eigen::Vector4d motor_gains_{Eigen::Vector4d::Ones()};
  FlightEnvironment environment_;

  FlightState flight_state_;
  CrawlState crawl_state_;
  TruthState truth_;

  int64_t next_odometry_ns_;
  int64_t next_imu_ns_;
  int64_t next_camera_ns_;

  bool in_contact_{false};
  bool liftoff_blocked_{false};
  uint32_t collision_count_{0};
  uint32_t touchdown_count_{0};
  uint32_t rejected_servo_commands_{0};

  std::vector<OdometrySample> odometry_out_;
  std::vector<ImuSample> imu_out_;
  std::vector<DepthFrame> camera_out_;
  std::vector<CollisionEvent> collisions_out_;
  std::vector<TouchdownEvent> touchdowns_out_;
  std::vector<VehicleCommandAck> acks_out_;
};

}  // namespace hyfcq::vehicle_sim
