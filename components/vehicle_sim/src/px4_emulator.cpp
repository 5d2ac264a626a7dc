#include "hyfcq/vehicle_sim/px4_emulator.hpp"

#include <algorithm>
#include <cmath>

#include "hyfcq/common/units.hpp"
#include "px4_frames.hpp"

namespace hyfcq::vehicle_sim {
namespace {



bool finite(const RatesSetpointIn& m) {
  return std::isfinite(m.roll_radps) && std::isfinite(m.pitch_radps) &&
         std::isfinite(m.yaw_radps) && std::isfinite(m.thrust_body[0]) &&
         std::isfinite(m.thrust_body[1]) && std::isfinite(m.thrust_body[2]);
}

bool nearly(float a, float b) { return std::abs(a - b) < 1e-3f; }

/// COM_OBL_RC_ACT values (failsafe.cpp fromOffboardLossActParam, v1.14).
enum class OffboardLossAction : int {
  kPosition = 0, kAltitude = 1, kStabilized = 2, kReturn = 3, kLand = 4, kHold = 5,
  kTerminate = 6, kDisarm = 7,
};
/// DO_SET_MODE custom main mode POSCTL and AUTO sub mode LAND (px4_custom_mode.h).
constexpr float kPx4MainModePosctl = 3.0f;
constexpr float kPx4AutoSubModeLand = 6.0f;

}  // namespace

Px4Emulator::Px4Emulator(const Px4Config& config, const FlightConfig& flight)
    : config_(config), flight_(flight), thrust_curve_(flight) {}

bool Px4Emulator::stream_fresh(int64_t now_ns) const {
  const int64_t max_gap_ns = seconds_to_ns(1.0 / config_.offboard_min_rate_hz);
  return has_stream_ && now_ns - last_stream_ns_ < max_gap_ns;
}

bool Px4Emulator::offboard_signal_valid(int64_t now_ns) const {
  return stream_fresh(now_ns) &&
         now_ns - stream_start_ns_ >= seconds_to_ns(config_.offboard_warmup_s);
}

void Px4Emulator::on_offboard_control_mode(const OffboardControlModeIn& msg, int64_t now_ns) {
  if (!msg.body_rate) {
    has_stream_ = false;  // only the body-rate interface is emulated
    return;
  }
  if (!stream_fresh(now_ns)) stream_start_ns_ = now_ns;  // (re)start of a continuous stream
  has_stream_ = true;
  last_stream_ns_ = now_ns;
}

void Px4Emulator::on_rates_setpoint(const RatesSetpointIn& msg, int64_t /*now_ns*/) {
  if (!finite(msg)) {
    ++rejected_setpoints_;
    return;
  }
  setpoint_ = msg;
  has_setpoint_ = true;
}

void Px4Emulator::set_nav_state(NavState s, int64_t now_ns) {
  if (s != nav_state_) nav_state_timestamp_ns_ = now_ns;
  nav_state_ = s;
}

void Px4Emulator::enter_hold(int64_t now_ns, const TruthState& truth, bool failsafe) {
  hold_position_m_ = truth.position_m;
  hold_yaw_rad_ = yaw_of(truth.attitude);
  failsafe_ = failsafe;
  set_nav_state(NavState::kAutoLoiter, now_ns);
}

void Px4Emulator::enter_land(int64_t now_ns, const TruthState& truth, bool failsafe) {
  hold_position_m_ = truth.position_m;
  hold_yaw_rad_ = yaw_of(truth.attitude);
  failsafe_ = failsafe;
  set_nav_state(NavState::kAutoLand, now_ns);
}

void Px4Emulator::disarm() {
  arming_state_ = ArmingState::kStandby;
  armed_time_ns_ = 0;
  takeoff_time_ns_ = 0;  // behaviour 7: takeoff_time lives until disarm
}

bool Px4Emulator::mode_can_run(NavState mode, int64_t now_ns) const {
  switch (mode) {
    case NavState::kOffboard: return offboard_signal_valid(now_ns) && config_.local_position_valid;
    case NavState::kAutoLoiter:
      return config_.local_position_valid && config_.global_position_valid;
    case NavState::kPosctl: return config_.rc_available && config_.local_position_valid;
    case NavState::kAutoLand: return true;
    case NavState::kManual: return true;  // RC requirement not modelled (header, item 6)
  }
  return false;
}

NavState Px4Emulator::offboard_loss_mode() const {
  switch (static_cast<OffboardLossAction>(config_.offboard_loss_action)) {
    case OffboardLossAction::kPosition:
    case OffboardLossAction::kAltitude:
    case OffboardLossAction::kStabilized:
      if (config_.rc_available && config_.local_position_valid) return NavState::kPosctl;
      break;
    case OffboardLossAction::kReturn:  // RTL itself is not emulated: Hold where it could run
    case OffboardLossAction::kHold:
      if (config_.global_position_valid && config_.local_position_valid) {
        return NavState::kAutoLoiter;
      }
      break;
    case OffboardLossAction::kLand:
    case OffboardLossAction::kTerminate:
    case OffboardLossAction::kDisarm:
      break;
  }
  return NavState::kAutoLand;  // the fallback that can always run (header, item 8)
}

VehicleCommandAck Px4Emulator::on_vehicle_command(const VehicleCommandIn& cmd, int64_t now_ns,
                                                  const TruthState& truth) {
  VehicleCommandAck ack;
  ack.timestamp_ns = now_ns;
  ack.command = cmd.command;
  switch (cmd.command) {
    case kCmdComponentArmDisarm: {
      if (nearly(cmd.param1, 1.0f)) {
        if (arming_state_ == ArmingState::kArmed) {
          ack.result = CommandResult::kAccepted;
        } else if (!landed_) {
          ack.result = CommandResult::kDenied;  // arming only when the land detector says landed
        } else if (!mode_can_run(nav_state_, now_ns) &&
                   !(nav_state_ == NavState::kOffboard && stream_fresh(now_ns))) {
          ack.result = CommandResult::kDenied;  // the selected mode cannot run
        } else {
          arming_state_ = ArmingState::kArmed;
          armed_time_ns_ = now_ns;
          ack.result = CommandResult::kAccepted;
        }
      } else if (nearly(cmd.param1, 0.0f)) {
        if (landed_ || nearly(cmd.param2, kForceDisarmMagic)) {
          disarm();
          ack.result = CommandResult::kAccepted;
        } else {
          ack.result = CommandResult::kDenied;  // no disarm in the air without force
        }
      } else {
        ack.result = CommandResult::kDenied;
      }
      break;
    }
    case kCmdDoSetMode: {
      const bool custom =
          (static_cast<int>(cmd.param1) & static_cast<int>(kSetModeCustomFlag)) != 0;
      if (!custom) {
        ack.result = CommandResult::kUnsupported;
      } else if (nearly(cmd.param2, kPx4MainModeOffboard)) {
        if (mode_can_run(NavState::kOffboard, now_ns)) {
          failsafe_ = false;
          set_nav_state(NavState::kOffboard, now_ns);
          ack.result = CommandResult::kAccepted;
        } else {
          ack.result = CommandResult::kTemporarilyRejected;
        }
      } else if (nearly(cmd.param2, kPx4MainModeAuto) &&
                 nearly(cmd.param3, kPx4AutoSubModeLoiter)) {
        if (mode_can_run(NavState::kAutoLoiter, now_ns)) {
          enter_hold(now_ns, truth, /*failsafe=*/false);
          ack.result = CommandResult::kAccepted;
        } else {
          ack.result = CommandResult::kTemporarilyRejected;  // no global position (item 4)
        }
      } else if (nearly(cmd.param2, kPx4MainModeAuto) &&
                 nearly(cmd.param3, kPx4AutoSubModeLand)) {
        enter_land(now_ns, truth, /*failsafe=*/false);
        ack.result = CommandResult::kAccepted;
      } else if (nearly(cmd.param2, kPx4MainModePosctl)) {
        if (mode_can_run(NavState::kPosctl, now_ns)) {
          enter_hold(now_ns, truth, /*failsafe=*/false);
          set_nav_state(NavState::kPosctl, now_ns);
          ack.result = CommandResult::kAccepted;
        } else {
          ack.result = CommandResult::kTemporarilyRejected;
        }
      } else {
        ack.result = CommandResult::kUnsupported;
      }
      break;
    }
    case kCmdNavLand: {
      enter_land(now_ns, truth, /*failsafe=*/false);
      ack.result = CommandResult::kAccepted;
      break;
    }
    default:
      ack.result = CommandResult::kUnsupported;
      break;
  }
  return ack;
}

void Px4Emulator::update_land_detector(int64_t now_ns, const TruthState& truth) {
  const int64_t stage_ns = seconds_to_ns(config_.land_trigger_time_s / 3.0);
  const bool was_landed = landed_;
  if (arming_state_ != ArmingState::kArmed) {
    // Disarmed: landed (and every stage already held, so arming keeps it).
    ground_contact_ = maybe_landed_ = landed_ = true;
  } else {
    const ActuatorDemand d = demand(truth);
    const bool low_thrust = !d.motors_on || d.throttle < config_.land_low_throttle;
    const bool contact = low_thrust &&
                         std::abs(truth.velocity_mps.z()) < config_.land_max_vertical_speed_mps &&
                         truth.velocity_mps.head<2>().norm() < config_.land_max_horizontal_speed_mps;
    if (!contact) {
      ground_contact_ = maybe_landed_ = landed_ = false;
      ground_contact_candidate_since_ns_ = maybe_landed_since_ns_ = landed_since_ns_ = -1;
    } else {
      // Each stage becomes true after its condition held for a stage time and stays true while
      // the conditions hold (hysteresis, as PX4's systemlib::Hysteresis).
      if (!ground_contact_) {
        if (ground_contact_candidate_since_ns_ < 0) ground_contact_candidate_since_ns_ = now_ns;
        ground_contact_ = now_ns - ground_contact_candidate_since_ns_ >= stage_ns;
      }
      const bool still = truth.body_rates_radps.norm() < config_.land_max_rotation_radps;
      if (!(ground_contact_ && still)) {
        maybe_landed_ = landed_ = false;
        maybe_landed_since_ns_ = landed_since_ns_ = -1;
      } else {
        if (!maybe_landed_) {
          if (maybe_landed_since_ns_ < 0) maybe_landed_since_ns_ = now_ns;
          maybe_landed_ = now_ns - maybe_landed_since_ns_ >= stage_ns;
        }
        if (maybe_landed_ && !landed_) {
          if (landed_since_ns_ < 0) landed_since_ns_ = now_ns;
          landed_ = now_ns - landed_since_ns_ >= stage_ns;
        }
      }
    }
  }
  if (landed_ && !was_landed) landed_at_ns_ = now_ns;
}

void Px4Emulator::update(int64_t now_ns, const TruthState& truth) {
  update_land_detector(now_ns, truth);
  const bool armed = arming_state_ == ArmingState::kArmed;
  if (armed && !landed_ && takeoff_time_ns_ == 0) takeoff_time_ns_ = now_ns;  // item 7
  // Auto-disarm (item 11): COM_DISARM_LAND after a flight, COM_DISARM_PRFLT before one.
  if (armed && landed_) {
    const double delay_s =
        takeoff_time_ns_ != 0 ? config_.disarm_land_s : config_.disarm_preflight_s;
    const int64_t since_ns = std::max(landed_at_ns_, armed_time_ns_);
    if (delay_s > 0.0 && now_ns - since_ns >= seconds_to_ns(delay_s)) disarm();
  }
  // Offboard loss (item 8).
  if (nav_state_ == NavState::kOffboard &&
      (!has_stream_ || now_ns - last_stream_ns_ > seconds_to_ns(config_.offboard_loss_timeout_s))) {
    const auto action = static_cast<OffboardLossAction>(config_.offboard_loss_action);
    if (action == OffboardLossAction::kTerminate || action == OffboardLossAction::kDisarm) {
      failsafe_ = true;
      disarm();
      set_nav_state(NavState::kManual, now_ns);
    } else {
      const NavState mode = offboard_loss_mode();
      if (mode == NavState::kAutoLand) {
        enter_land(now_ns, truth, /*failsafe=*/true);
      } else {
        enter_hold(now_ns, truth, /*failsafe=*/true);
        set_nav_state(mode, now_ns);
      }
    }
  }
  // The failsafe clears with its condition (the stream is back); the mode stays.
  if (failsafe_ && nav_state_ != NavState::kOffboard && stream_fresh(now_ns)) failsafe_ = false;
}

ActuatorDemand Px4Emulator::demand(const TruthState& truth) const {
  ActuatorDemand d;
  if (arming_state_ != ArmingState::kArmed) return d;  // motors off
  d.motors_on = true;
  switch (nav_state_) {
    case NavState::kOffboard: {
      if (!has_setpoint_) return d;
      d.throttle = std::clamp(-static_cast<double>(setpoint_.thrust_body[2]), 0.0, 1.0);
      d.body_rates_radps = detail::frd_to_flu(
          Eigen::Vector3d(setpoint_.roll_radps, setpoint_.pitch_radps, setpoint_.yaw_radps));
      return d;
    }
    case NavState::kAutoLand: {
      if (truth.landed) return d;  // idle on the ground
      Eigen::Vector3d target = hold_position_m_;
      target.z() = truth.position_m.z();
      return position_hold(truth, target, Eigen::Vector3d(0.0, 0.0, -config_.land_speed_mps),
                           /*hold_z=*/false);
    }
    case NavState::kAutoLoiter:
    case NavState::kPosctl:
    case NavState::kManual:
    default: {
      if (truth.landed) return d;  // stop on the ground
      return position_hold(truth, hold_position_m_, Eigen::Vector3d::Zero(), /*hold_z=*/true);
    }
  }
}

ActuatorDemand Px4Emulator::position_hold(const TruthState& truth, const Eigen::Vector3d& target_m,
                                          const Eigen::Vector3d& target_velocity_mps,
                                          bool hold_z) const {
  ActuatorDemand d;
  d.motors_on = true;
  const double g = flight_.gravity_mps2;
  Eigen::Vector3d e_p = target_m - truth.position_m;
  if (!hold_z) e_p.z() = 0.0;
  Eigen::Vector3d a = config_.hold_kp_per_s2 * e_p +
                      config_.hold_kv_per_s * (target_velocity_mps - truth.velocity_mps);
  if (a.norm() > config_.hold_max_accel_mps2) a *= config_.hold_max_accel_mps2 / a.norm();
  a.z() += g;
  // Tilt limit: keep the vertical component, shrink the horizontal one.
  const double max_h = std::tan(config_.hold_max_tilt_rad) * std::max(a.z(), 0.1 * g);
  if (a.head<2>().norm() > max_h) a.head<2>() *= max_h / a.head<2>().norm();
  a.z() = std::max(a.z(), 0.1 * g);
  const Eigen::Vector3d z_des = a.normalized();
  const Eigen::Matrix3d R = truth.attitude.toRotationMatrix();
  const double thrust = flight_.mass_kg * a.dot(R.col(2));
  d.throttle = thrust_curve_.throttle_for(std::max(thrust, 0.0));
  // Desired attitude from z_des and the held yaw (px4ctrl-style construction).
  const Eigen::Vector3d x_c(std::cos(hold_yaw_rad_), std::sin(hold_yaw_rad_), 0.0);
  const Eigen::Vector3d y_des = z_des.cross(x_c).normalized();
  const Eigen::Vector3d x_des = y_des.cross(z_des);
  Eigen::Matrix3d R_des;
  R_des.col(0) = x_des;
  R_des.col(1) = y_des;
  R_des.col(2) = z_des;
  const Eigen::Quaterniond q_e = truth.attitude.conjugate() * Eigen::Quaterniond(R_des);
  const double sign = q_e.w() >= 0.0 ? 1.0 : -1.0;
  Eigen::Vector3d rates = 2.0 * config_.hold_attitude_gain_per_s * sign * q_e.vec();
  rates = rates.cwiseMax(-config_.hold_max_rate_radps).cwiseMin(config_.hold_max_rate_radps);
  d.body_rates_radps = rates;
  return d;
}

Px4Status Px4Emulator::status(int64_t now_ns) const {
  Px4Status s;
  s.arming_state = arming_state_;
  s.nav_state = nav_state_;
  s.nav_state_timestamp_ns = nav_state_timestamp_ns_;
  s.armed_time_ns = armed_time_ns_;
  s.takeoff_time_ns = takeoff_time_ns_;
  s.failsafe = failsafe_;
  s.offboard_signal_valid = offboard_signal_valid(now_ns);
  s.landed = landed_;
  s.ground_contact = ground_contact_;
  s.maybe_landed = maybe_landed_;
  return s;
}

}  // namespace hyfcq::vehicle_sim
