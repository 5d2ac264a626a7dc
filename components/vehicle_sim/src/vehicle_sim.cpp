#include "hyfcq/vehicle_sim/vehicle_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/units.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr double kMinDynamicsRate_hz = 500.0;
constexpr double kMaxDynamicsRate_hz = 100000.0;
/// Undrained queues are capped (oldest dropped) so a forgotten consumer cannot exhaust memory.
constexpr size_t kMaxQueuedSamples = 100000;
constexpr size_t kMaxQueuedFrames = 64;
/// A contact ends only once the clearance exceeds this (no event flicker while pushing) [m].
constexpr double kContactRelease_m = 0.01;
/// Noise stream ids for derive_seed.
constexpr uint64_t kOdometryStream = 1;
constexpr uint64_t kImuStream = 2;
constexpr uint64_t kCameraStream = 3;
constexpr uint64_t kWindStream = 4;
constexpr uint64_t kMotorStream = 5;

int64_t validated_step_ns(const VehicleSimConfig& c) {
  if (!(c.dynamics_rate_hz >= kMinDynamicsRate_hz && c.dynamics_rate_hz <= kMaxDynamicsRate_hz)) {
    throw std::invalid_argument("VehicleSimConfig: dynamics_rate_hz must be in [500, 100000]");
  }
  if (!(c.collision.radius_m >= 0.0) || !std::isfinite(c.collision.center_height_m)) {
    throw std::invalid_argument("VehicleSimConfig: collision radius must be >= 0");
  }
  return std::llround(kNsPerS / c.dynamics_rate_hz);
}

template <class T>
void push_capped(std::vector<T>& queue, T item, size_t cap) {
  if (queue.size() >= cap) queue.erase(queue.begin(), queue.begin() + static_cast<long>(cap / 2));
  queue.push_back(std::move(item));
}

template <class T>
std::vector<T> take(std::vector<T>& queue) {
  std::vector<T> out;
  out.swap(queue);
  return out;
}

}  // namespace

VehicleSim::VehicleSim(const VehicleSimConfig& config, Scenario scenario, int64_t start_time_ns)
    : config_(config),
      scenario_(std::move(scenario)),
      step_ns_(validated_step_ns(config)),
      step_s_(static_cast<double>(step_ns_) / kNsPerS),
      now_ns_(start_time_ns),
      flight_(config.flight),
      crawl_(config.crawl),
      morph_(config.morph),
      px4_(config.px4, config.flight),
      odometry_(config.odometry, derive_seed(config.seed, kOdometryStream)),
      imu_(config.imu, derive_seed(config.seed, kImuStream)),
      wind_(config.wind, derive_seed(config.seed, kWindStream)),
      start_time_ns_(start_time_ns),
      next_odometry_ns_(start_time_ns),
      next_imu_ns_(start_time_ns),
      next_camera_ns_(start_time_ns) {
  if (config.camera.enabled) {
    camera_.emplace(config.camera, derive_seed(config.seed, kCameraStream));
  }
  const double spread = config.flight.motor_thrust_gain_spread;
  if (!(spread >= 0.0 && spread < 1.0)) {
    throw std::invalid_argument("VehicleSimConfig: motor_thrust_gain_spread must be in [0, 1)");
  }
  if (spread > 0.0) {
    NoiseSource motor_noise(derive_seed(config.seed, kMotorStream));
    for (int i = 0; i < 4; ++i) {
      motor_gains_[i] = 1.0 + spread * (2.0 * motor_noise.uniform01() - 1.0);
    }
    // PX4 quad x: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right. Left motors roll the
    // body about +x (FLU), rear motors pitch it about +y (nose down).
    const Eigen::Vector4d& g = motor_gains_;
    const double roll_imbalance = ((g[1] + g[2]) - (g[0] + g[3])) / 4.0;
    const double pitch_imbalance = ((g[1] + g[3]) - (g[0] + g[2])) / 4.0;
    environment_.rate_bias_radps =
        config.flight.motor_imbalance_rate_bias_radps *
        Eigen::Vector3d(roll_imbalance, pitch_imbalance, 0.0);
  }
  reset_pose(scenario_.start.position_m, scenario_.start.yaw_rad, config.morph.initial);
  sample_sensors();  // first samples at the start time
}

void VehicleSim::reset_pose(const Eigen::Vector3d& position_m, double yaw_rad,
                            MorphConfiguration configuration) {
  const bool airborne = position_m.z() > 0.0;
  if (airborne && configuration != MorphConfiguration::kFly) {
    throw std::invalid_argument("VehicleSim::reset_pose: airborne start needs FLY configuration");
  }
  MorphConfig morph_config = config_.morph;
  morph_config.initial = configuration;
  morph_ = MorphModel(morph_config);
  flight_state_ = FlightState{};
  flight_state_.position_m =
      Eigen::Vector3d(position_m.x(), position_m.y(), std::max(0.0, position_m.z()));
  flight_state_.attitude = level_attitude(yaw_rad);
  flight_state_.landed = !airborne;
  flight_state_.motor_throttle = airborne ? config_.flight.hover_throttle : 0.0;
  sync_crawl_from_flight();
  const Locomotion loco = airborne                                    ? Locomotion::kFlying
                          : configuration == MorphConfiguration::kFly ? Locomotion::kLandedFly
                                                                      : Locomotion::kCrawling;
  update_truth(Eigen::Vector3d::Zero(), loco);
  in_contact_ = false;
}

// ------------------------------------------------------------------------------- inputs

void VehicleSim::on_offboard_control_mode(const OffboardControlModeIn& msg) {
  px4_.on_offboard_control_mode(msg, now_ns_);
}

void VehicleSim::on_rates_setpoint(const RatesSetpointIn& msg) {
  px4_.on_rates_setpoint(msg, now_ns_);
}

VehicleCommandAck VehicleSim::on_vehicle_command(const VehicleCommandIn& cmd) {
  const VehicleCommandAck ack = px4_.on_vehicle_command(cmd, now_ns_, truth_);
  push_capped(acks_out_, ack, kMaxQueuedSamples);
  return ack;
}

bool VehicleSim::on_servo_command(MorphConfiguration target) {
  const bool ok = morph_.command(target, /*allowed=*/flight_state_.landed);
  if (!ok) ++rejected_servo_commands_;
  return ok;
}

// ------------------------------------------------------------------------------- stepping

void VehicleSim::step_to(int64_t t_ns) {
  while (now_ns_ + step_ns_ <= t_ns) step_once();
}

void VehicleSim::sync_crawl_from_flight() {
  const double yaw = yaw_of(flight_state_.attitude);
  crawl_state_.position_m = flight_state_.position_m.head<2>();
  crawl_state_.yaw_rad = yaw;
  const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
  crawl_state_.forward_speed_mps = heading.dot(flight_state_.velocity_mps.head<2>());
  crawl_state_.lateral_speed_mps = 0.0;
  crawl_state_.yaw_rate_radps = 0.0;
}

void VehicleSim::sync_flight_from_crawl(double dt_s, double throttle) {
  flight_state_.position_m =
      Eigen::Vector3d(crawl_state_.position_m.x(), crawl_state_.position_m.y(), 0.0);
  const Eigen::Vector2d v = CrawlModel::world_velocity_mps(crawl_state_);
  flight_state_.velocity_mps = Eigen::Vector3d(v.x(), v.y(), 0.0);
  flight_state_.attitude = level_attitude(crawl_state_.yaw_rad);
  flight_state_.body_rates_radps = Eigen::Vector3d(0.0, 0.0, crawl_state_.yaw_rate_radps);
  const double alpha = 1.0 - std::exp(-dt_s / config_.flight.motor_time_constant_s);
  flight_state_.motor_throttle += alpha * (throttle - flight_state_.motor_throttle);
  flight_state_.landed = true;
}

double VehicleSim::battery_thrust_factor(int64_t t_ns) const {
  const double end = config_.flight.battery_end_thrust_fraction;
  if (end == 1.0) return 1.0;
  const double elapsed_s = static_cast<double>(t_ns - start_time_ns_) / kNsPerS;
  const double progress = std::clamp(elapsed_s / config_.flight.battery_sag_duration_s, 0.0, 1.0);
  return 1.0 - (1.0 - end) * progress;
}

void VehicleSim::step_once() {
  const double battery = battery_thrust_factor(now_ns_);
  environment_.thrust_scale = battery * motor_gains_.mean();
  if (wind_.active()) environment_.wind_world_mps = wind_.step(step_s_);
  px4_.update(now_ns_, truth_);
  const ActuatorDemand demand = px4_.demand(truth_);
  const double throttle = demand.motors_on ? std::clamp(demand.throttle, 0.0, 1.0) : 0.0;
  morph_.step(step_s_);

  const Eigen::Vector3d previous_position = flight_state_.position_m;
  const Eigen::Vector3d previous_velocity = flight_state_.velocity_mps;
  const MorphStatus::Phase phase = morph_.status().phase;
  Locomotion locomotion = Locomotion::kFlying;

  if (flight_state_.landed && phase != MorphStatus::Phase::kFly) {
    // On the ground, arms folded or moving: the crawler model owns the state.
    const bool drive = phase == MorphStatus::Phase::kCrawl && demand.motors_on;
    crawl_.step(crawl_state_, throttle, demand.body_rates_radps.z(), step_s_, drive, battery);
    sync_flight_from_crawl(step_s_, throttle);
    const double weight = config_.flight.mass_kg * config_.flight.gravity_mps2;
    liftoff_blocked_ =
        flight_.thrust_curve().thrust_n(throttle) > weight * (1.0 + config_.flight.liftoff_margin);
    locomotion =
        phase == MorphStatus::Phase::kCrawl ? Locomotion::kCrawling : Locomotion::kMorphing;
  } else {
    FlightCommand command;
    command.throttle = throttle;
    command.body_rates_radps = demand.motors_on ? demand.body_rates_radps : Eigen::Vector3d::Zero();
    const FlightStepResult result =
        flight_.step(flight_state_, command, step_s_,
                     /*liftoff_allowed=*/phase == MorphStatus::Phase::kFly, environment_);
    if (result.touched_down) {
      ++touchdown_count_;
      TouchdownEvent event;
      event.timestamp_ns = now_ns_ + step_ns_;
      event.position_m = flight_state_.position_m;
      event.vertical_speed_mps = result.touchdown_vertical_speed_mps;
      push_capped(touchdowns_out_, event, kMaxQueuedSamples);
    }
    sync_crawl_from_flight();
    liftoff_blocked_ = false;
    locomotion = flight_state_.landed ? Locomotion::kLandedFly : Locomotion::kFlying;
  }

  now_ns_ += step_ns_;
  update_appearing_boxes();
  check_collision(previous_position);
  update_truth((flight_state_.velocity_mps - previous_velocity) / step_s_, locomotion);
  sample_sensors();
}

void VehicleSim::update_appearing_boxes() {
  const double t_s = static_cast<double>(now_ns_ - start_time_ns_) / kNsPerS;
  for (const AppearingBox& a : scenario_.appearing_boxes) {
    if (a.at_s <= t_s) {
      scenario_ = scenario_.at_time(t_s);
      return;
    }
  }
}

void VehicleSim::check_collision(const Eigen::Vector3d& previous_position_m) {
  const Eigen::Vector3d up(0.0, 0.0, config_.collision.center_height_m);
  const double radius = config_.collision.radius_m;
  const double clearance = scenario_.obstacle_distance(flight_state_.position_m + up) - radius;
  const bool contact = clearance <= 0.0;
  if (contact && !in_contact_) {
    ++collision_count_;
    CollisionEvent event;
    event.timestamp_ns = now_ns_;
    event.position_m = flight_state_.position_m;
    event.clearance_m = clearance + radius;
    push_capped(collisions_out_, event, kMaxQueuedSamples);
  }
  in_contact_ = contact || (in_contact_ && clearance < kContactRelease_m);
  if (contact && config_.collision.block_motion) {
    const double previous_clearance =
        scenario_.obstacle_distance(previous_position_m + up) - radius;
    if (clearance < previous_clearance) {
      // Moving deeper: undo the step and stop (the obstacle absorbs the motion).
      flight_state_.position_m = previous_position_m;
      flight_state_.velocity_mps.setZero();
      crawl_state_.position_m = previous_position_m.head<2>();
      crawl_state_.forward_speed_mps = 0.0;
      crawl_state_.lateral_speed_mps = 0.0;
    }
  }
}

void VehicleSim::update_truth(const Eigen::Vector3d& acceleration_mps2, Locomotion locomotion) {
  truth_.timestamp_ns = now_ns_;
  truth_.position_m = flight_state_.position_m;
  truth_.velocity_mps = flight_state_.velocity_mps;
  truth_.attitude = flight_state_.attitude;
  truth_.body_rates_radps = flight_state_.body_rates_radps;
  truth_.acceleration_mps2 = acceleration_mps2;
  truth_.motor_throttle = flight_state_.motor_throttle;
  truth_.landed = flight_state_.landed;
  truth_.locomotion = locomotion;
}

void VehicleSim::sample_sensors() {
  if (now_ns_ >= next_odometry_ns_) {
    odometry_.sample(truth_, now_ns_);
    next_odometry_ns_ += odometry_.period_ns();
    if (next_odometry_ns_ <= now_ns_) next_odometry_ns_ = now_ns_ + odometry_.period_ns();
  }
  std::vector<OdometrySample> released;
  odometry_.collect(now_ns_, released);
  for (auto& s : released) push_capped(odometry_out_, s, kMaxQueuedSamples);

  if (now_ns_ >= next_imu_ns_) {
    push_capped(imu_out_, imu_.sample(truth_, now_ns_, config_.flight.gravity_mps2),
                kMaxQueuedSamples);
    next_imu_ns_ += imu_.period_ns();
    if (next_imu_ns_ <= now_ns_) next_imu_ns_ = now_ns_ + imu_.period_ns();
  }
  if (camera_ && now_ns_ >= next_camera_ns_) {
    push_capped(camera_out_, camera_->capture(scenario_, truth_, now_ns_), kMaxQueuedFrames);
    next_camera_ns_ += camera_->period_ns();
    if (next_camera_ns_ <= now_ns_) next_camera_ns_ = now_ns_ + camera_->period_ns();
  }
}

// ------------------------------------------------------------------------------- outputs

SimStatus VehicleSim::status() const {
  SimStatus s;
  s.timestamp_ns = now_ns_;
  s.px4 = px4_.status(now_ns_);
  s.morph = morph_.status();
  s.locomotion = truth_.locomotion;
  s.in_contact = in_contact_;
  s.liftoff_blocked = liftoff_blocked_;
  s.collision_count = collision_count_;
  s.touchdown_count = touchdown_count_;
  s.rejected_servo_commands = rejected_servo_commands_;
  return s;
}

std::vector<OdometrySample> VehicleSim::take_odometry() { return take(odometry_out_); }
std::vector<ImuSample> VehicleSim::take_imu() { return take(imu_out_); }
std::vector<DepthFrame> VehicleSim::take_depth_frames() { return take(camera_out_); }
std::vector<CollisionEvent> VehicleSim::take_collisions() { return take(collisions_out_); }
std::vector<TouchdownEvent> VehicleSim::take_touchdowns() { return take(touchdowns_out_); }
std::vector<VehicleCommandAck> VehicleSim::take_command_acks() { return take(acks_out_); }

}  // namespace hyfcq::vehicle_sim
