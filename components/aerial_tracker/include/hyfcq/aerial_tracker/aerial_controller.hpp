#pragma once
/// @file px4ctrl-style aerial tracking law (paper Sect. V-B, "existing method" [c14]).
/// Pure library: no DDS headers, no clocks (time comes in as arguments).
///
/// Frames: world ENU-like (z up), body FLU; the orientation q rotates body → world.
///
///   e_p = clamp‖·‖(p_ref − p, max_position_error)        cascaded P-P position loop
///   v_c = v_ref + K_p ∘ e_p
///   e_v = clamp‖·‖(v_c − v, max_velocity_error)
///   a   = K_v ∘ e_v + a_ref + g e_z                      desired specific force [m/s²]
///   tilt limit: a_z ← max(a_z, min_collective_acc); |a_xy| ≤ a_z tan(max_tilt)
///   c   = max(a · z_B(est), min_collective_acc);  u = c / k      (k from ThrustEstimator)
///   z_B = a/|a|, x_C = (cos ψ_ref, sin ψ_ref, 0), y_B = (z_B × x_C)/|·|, x_B = y_B × z_B
///   ω_ff from ż_B = (j − z_B(z_B·j))/|a| and ψ̇_ref:
///     ω_ff = ½(z_B·ẏ_B − y_B·ż_B, x_B·ż_B − z_B·ẋ_B, y_B·ẋ_B − x_B·ẏ_B)  (desired body frame)
///   q_e = q_est⁻¹ q_d;  ω_fb = 2 K_ang sign(q_e,w) q_e,xyz, clamped to ±max_feedback_rate
///   ω   = ω_fb + R(q_e) ω_ff, clamped to ±max_body_rate
///
/// The thrust map k is estimated online (RLS, see thrust_estimator.hpp) from IMU body-z
/// specific force paired with the throttle commanded thrust_delay_{min,max}_s earlier.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <string>

#include "hyfcq/aerial_tracker/thrust_estimator.hpp"
#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/references.hpp"

namespace hyfcq::aerial_tracker {

/// Gains and limits. Defaults follow px4ctrl (Fast-Drone-250 ctrl_param_fpv.yaml) where it has
/// a value; the rate clamps follow px4ctrl's alg0 variant.
struct Config {
  double gravity_mps2{9.81};
  Eigen::Vector3d position_gain_kp{1.5, 1.5, 1.5};  ///< K_p per axis [1/s]
  Eigen::Vector3d velocity_gain_kv{1.5, 1.5, 1.5};  ///< K_v per axis [1/s]
  double max_position_error_m{1.0};                 ///< clamp on ‖e_p‖ [m]
  double max_velocity_error_mps{1.0};               ///< clamp on ‖e_v‖ [m/s]
  double max_tilt_rad{0.5235987755982988};          ///< 30° tilt limit [rad]
  double min_collective_acc_mps2{3.0};              ///< lower bound of a_z and of c [m/s²]
  double attitude_gain_k_ang{20.0};                 ///< K_ang [1/s]
  double max_feedback_rate_radps{4.0};              ///< clamp on each axis of ω_fb [rad/s]
  double max_body_rate_radps{6.0};                  ///< clamp on each axis of the output [rad/s]
  double throttle_min{0.0};                         ///< output throttle range [0..1]
  double throttle_max{1.0};
  double thrust_delay_min_s{0.035};  ///< IMU sample pairs with a throttle commanded
  double thrust_delay_max_s{0.045};  ///<   between these delays earlier [s]
  ThrustEstimatorConfig thrust{};    ///< RLS (hover throttle initial guess 0.30)

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// Reference from the mode manager (px4ctrl's PositionCommand), world frame.
using Setpoint = AerialReference;

/// Estimated state, world frame; orientation body (FLU) → world.
struct State {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};
};

enum class Status : uint8_t {
  kOk = 0,
  kNonFiniteSetpoint,  ///< setpoint rejected; output holds the current position level
  kInvalidState,       ///< NaN/Inf or degenerate quaternion; zero rates, hover throttle
};

const char* to_string(Status status);

/// Command for PX4's rate controller (SET_ATTITUDE_TARGET semantics) plus diagnostics.
struct Command {
  Status status{Status::kOk};
  double throttle{0.0};                                                 ///< collective [0..1]
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};            ///< FLU [rad/s]
  Eigen::Quaterniond attitude_desired{Eigen::Quaterniond::Identity()};  ///< body → world
  Eigen::Vector3d acceleration_desired_mps2{Eigen::Vector3d::Zero()};   ///< a incl. g, limited
  Eigen::Vector3d feedforward_rates_radps{Eigen::Vector3d::Zero()};     ///< ω_ff, desired body
  double collective_acc_mps2{0.0};                                      ///< c [m/s²]
  double thrust_to_acc_mps2{0.0};                                       ///< k used for this command
  bool tilt_limited{false};
  bool throttle_saturated{false};
};

/// Aerial tracker. Not thread-safe; call from one executor.
class AerialController {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit AerialController(const Config& config = Config{});

  /// One control step at time now_ns [ns]; records the throttle for the thrust estimator.
  Command compute(const Setpoint& setpoint, const State& state, int64_t now_ns);

  /// Feeds an IMU sample: body-frame specific force [m/s²] (reads +g along z at rest) taken at
  /// stamp_ns. Runs one RLS step if estimation is enabled and a throttle commanded
  /// thrust_delay_{min,max}_s earlier is on record. Returns true if the estimate was updated.
  bool add_imu_sample(const Eigen::Vector3d& specific_force_body_mps2, int64_t stamp_ns);

  /// Enables/disables the RLS (enable in flight only: px4ctrl runs it in hover and command
  /// control). Disabled by default so a crawling robot never corrupts the estimate.
  void set_thrust_estimation_enabled(bool enabled) { estimation_enabled_ = enabled; }
  bool thrust_estimation_enabled() const { return estimation_enabled_; }
  /// Resets the thrust map to the hover-throttle guess and clears the throttle history.
  void reset_thrust_estimate();
  /// Same, from a measured hover throttle (see ThrustEstimator::reset(double)).
  void reset_thrust_estimate(double hover_throttle);

  const ThrustEstimator& thrust_estimator() const { return estimator_; }
  const Config& config() const { return config_; }

 private:
  struct ThrottleRecord {
    int64_t stamp_ns;
    double throttle;
  };
  Command compute_valid(const Setpoint& setpoint, const State& state) const;
  void record_throttle(double throttle, int64_t stamp_ns);

  Config config_;
  ThrustEstimator estimator_;
  bool estimation_enabled_{false};
  std::deque<ThrottleRecord> throttle_history_;
};

/// Yaw [rad] of a body → world quaternion (Z-Y-X convention): the shared one.
using ::hyfcq::yaw_of;

}  // namespace hyfcq::aerial_tracker
