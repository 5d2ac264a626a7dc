#pragma once
/// @file Turn-capability governor of the improved ground tracker (not in the paper; issue 13).
///
/// A skid-steer crawler turns at most at ω_cap: its drive limits the commanded turn rate and the
/// tracks then slip (ICR model: the robot turns at 0.5-0.9 of that command, worn tracks less),
/// and unequal tracks make the limit differ left and right. Where the reference needs more,
/// ψ̇_d = κ ‖v_d‖ > ω_cap, the robot runs wide and the position error grows; pushing harder
/// (K_p p_e raises the speed) makes the curve even less reachable. Two parts:
///
///  - TurnCapabilityEstimator identifies ω_cap online, per turn direction, as the yaw rate the
///    robot reaches under the largest command the law can give: while the robot moves (forward
///    speed ≥ min_speed_mps) and the command, passed through a first-order model of the yaw lag
///    (command_time_constant_s), sits near the law's limit (|model| ≥ saturated_fraction ·
///    command_limit_radps) and the robot does not follow it — same sign, and
///    |model| − |measured| > max(shortfall_radps, shortfall_fraction · |model|) for at least
///    saturation_window_s — ω_cap of that direction moves towards |measured| (low-passed with
///    filter_time_constant_s). A robot that turns faster than ω_cap raises it at once (it has
///    shown it can). Prior: prior_radps; bounds [min_radps, max_radps]. A robot that merely turns
///    at a fraction of a command below the limit (slip, yaw_gain_estimation's k_ψ) is not
///    limited: a larger command would still turn it faster.
///
///  - ReferenceRetimer slows the reference down where it needs more turn rate than
///    turn_margin · ω_cap and lets it catch up where it can, so the robot stays on the path and
///    lags in time instead of cutting across or running wide. It keeps the setpoints of the last
///    history_s and tracks the reference at a virtual time τ ≤ t (the newest setpoint's stamp):
///
///      dτ/dt = ρ = min(1 + (t − τ) / catch_up_time_s, max_rate,
///                      turn_margin · ω_cap(side) / |ψ̇_d(τ..τ+preview)|,
///                      speed_margin · V_max / ‖v_d(τ)‖,
///                      (max(0, v̂·t̂) + follow_gain · (e_along + follow_lead_m)) / ‖v_d(τ)‖)
///
///    with ψ̇_d the reference's own yaw rate over the setpoints between τ and τ + preview_s (the
///    part of the future that is known while lagging), V_max the speed at the throttle cap with
///    the identified crawl map. The last term keeps the virtual point near the robot while it
///    lags: t̂ is the reference's direction at τ, e_along = (p̂ − p_d(τ))·t̂ (> 0: the robot is
///    ahead); without it a reference that catches up runs away from a robot that cannot follow
///    and the bearing term then cuts across the curve (it may take ρ below min_rate, which
///    bounds the other terms). The setpoint handed to the law is the one
///    at τ (interpolated), its velocity and rates scaled by ρ (AdaptiveGroundController does the
///    scaling). While τ = t the setpoint passes through untouched; a lag below snap_lag_s with
///    limits that allow ρ ≥ 1 snaps τ to t. A position jump between successive setpoints (a new
///    plan), a stamp going backwards or a gap restarts it at τ = t. Off by default
///    (max_lag_s = 0).
///
///    Besides (and by default only this, max_lag_s = 0), the speed target V_t is limited to
///    max(‖v_d‖, turn_margin · ω_cap / κ) with κ the largest path curvature |Δψ_d| / ‖Δp_d‖ of
///    the setpoints in that window (speed_limit_mps(); AdaptiveGroundController takes the
///    max): otherwise the position feedback K_p p_e of a robot outside a curve raises the
///    speed exactly when it has to turn tighter (measured on the `nominal` lemniscate: at the
///    largest error the robot drove 10-35 % faster than the reference, yaw command at its
///    limit). The reference speed itself is kept, so the robot does not fall behind in time.
///
/// Pure library: times are passed in (ns), no clocks, no DDS.
#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <string>

#include "hyfcq/ground_tracker/ground_controller.hpp"

namespace hyfcq::ground_tracker {

/// Parameters of TurnCapabilityEstimator. Defaults est.: chosen on the paper's circle and
/// lemniscate in vehicle_sim (README "Ground tracker: paper law and improved law").
struct TurnCapabilityConfig {
  /// ω_cap before anything was learnt [rad/s]. est.: below vehicle_sim's default crawler
  /// (1.5 rad/s) and inside the 0.85-1.3 rad/s the `nominal` profile's tracks reach under the
  /// largest command; chosen on the paper's lemniscate (README), whose tightest turn needs 1.16.
  double prior_radps{1.2};
  double min_radps{0.2};                  ///< lower bound on the identified ω_cap [rad/s]
  double max_radps{2.0};                  ///< upper bound on the identified ω_cap [rad/s]
  double command_limit_radps{2.0};        ///< the law's |ψ̇| limit (AdaptiveGroundController sets it) [rad/s]
  double saturated_fraction{0.9};         ///< |lagged command| from this fraction of the limit on counts as "at the limit" [-]
  double min_speed_mps{0.3};              ///< learn only above this forward speed [m/s] (no-pivot limit below)
  double command_time_constant_s{0.2};    ///< first-order model of the yaw-rate lag [s]
  double shortfall_radps{0.1};            ///< absolute part of the "not following" test [rad/s]
  double shortfall_fraction{0.15};        ///< relative part of that test [-]
  double saturation_window_s{0.15};       ///< the shortfall must last this long [s]
  double filter_time_constant_s{0.3};     ///< low-pass of ω_cap towards the measured rate [s]
  double measurement_time_constant_s{0.1};///< low-pass of the measured yaw rate [s]

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// Online estimate of the robot's achievable yaw rate, left (+) and right (−). Pure, stateful.
class TurnCapabilityEstimator {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit TurnCapabilityEstimator(const TurnCapabilityConfig& config = TurnCapabilityConfig{});
  void reset();
  /// The yaw-rate command sent at now_ns (feeds the lag model).
  void record_command(int64_t now_ns, double yaw_rate_cmd_radps);
  /// One measurement at its sample time: measured yaw rate and forward speed. Non-finite input
  /// is refused (counted), stamps not newer than the last are ignored.
  void add_measurement(int64_t stamp_ns, double yaw_rate_radps, double forward_speed_mps);
  /// ω_cap of the turn direction of `yaw_rate_sign` (≥ 0: left) [rad/s].
  double capability_radps(double yaw_rate_sign) const;
  /// Samples in which the robot did not follow the command (after the window).
  uint64_t saturated_count() const { return saturated_count_; }
  uint64_t refused_count() const { return refused_count_; }
  const TurnCapabilityConfig& config() const { return config_; }

 private:
  TurnCapabilityConfig config_;
  std::array<double, 2> capability_radps_{};  ///< [0] left, [1] right
  double command_radps_{0.0};                 ///< last recorded command
  double model_radps_{0.0};                   ///< the command through the lag model
  double measured_radps_{0.0};                ///< low-passed measurement
  int64_t last_command_ns_{0};
  bool have_command_{false};
  int64_t last_stamp_ns_{0};
  bool have_measurement_{false};
  double shortfall_s_{0.0};
  uint64_t saturated_count_{0};
  uint64_t refused_count_{0};
};

/// Parameters of ReferenceRetimer. Defaults est. (see TurnCapabilityConfig).
struct RetimerConfig {
  double turn_margin{0.95};          ///< fraction of ω_cap the reference may ask for [-], est. (lemniscate)
  double speed_margin{0.9};          ///< fraction of the speed at the throttle cap [-]
  double max_rate{1.5};              ///< bound on ρ while catching up [-]
  double min_rate{0.1};              ///< bound below on ρ while the reference moves [-]
  double catch_up_time_s{1.0};       ///< the time lag closes with this time constant [s]
  double preview_s{0.5};             ///< look-ahead on the known setpoints for ψ̇_d [s]
  double history_s{30.0};            ///< setpoints kept [s]
  /// Bound on t − τ [s]; 0 (default) = never retime, only the speed limit. Retiming keeps a
  /// turn-limited robot on the path but makes it late, and the paper's metrics judge the time
  /// (README "Ground tracker: paper law and improved law").
  double max_lag_s{0.0};
  double max_gap_s{0.2};             ///< setpoint gap that restarts [s]
  double jump_m{0.3};                ///< position step beyond ‖v‖ Δt that restarts [m]
  double snap_lag_s{0.02};           ///< a lag below this closes at once when ρ ≥ 1 is allowed [s]
  double rest_speed_mps{0.05};       ///< ‖v_d‖ up to this: at rest, its yaw does not count [m/s]
  double follow_gain{2.0};           ///< pull of the virtual point to the robot [1/s] (= K_p; 0 = off), est.
  double follow_lead_m{0.1};         ///< the virtual point may lead the robot by this [m], est.

  std::string validate() const;
};

/// The reference at a virtual time τ ≤ t (see the file comment). Pure, stateful.
class ReferenceRetimer {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit ReferenceRetimer(const RetimerConfig& config = RetimerConfig{});
  void reset();
  /// Stores a setpoint (repeated stamps ignored; non-finite, backwards, gaps, jumps restart).
  void add_setpoint(int64_t stamp_ns, const Setpoint& setpoint);
  /// Advances τ to now_ns with the current limits. left/right_capability_radps: ω_cap;
  /// max_speed_mps: V_max; robot_position_m / robot_velocity_mps: the robot (x-y). Returns ρ.
  double advance(int64_t now_ns, double left_capability_radps, double right_capability_radps,
                 double max_speed_mps, const Eigen::Vector2d& robot_position_m,
                 const Eigen::Vector2d& robot_velocity_mps);
  /// True while τ lags the newest setpoint (the output differs from it).
  bool lagging() const;
  /// The setpoint at τ, interpolated, velocity NOT scaled by ρ (the newest setpoint itself while
  /// not lagging). Its rates per virtual time times ρ are the rates per real time.
  Setpoint setpoint() const;
  /// τ as a stamp [ns] (the newest setpoint's stamp while not lagging).
  int64_t virtual_stamp_ns() const;
  /// t − τ [s].
  double lag_s() const;
  double rate() const { return rate_; }
  /// ψ̇_d the last advance() limited against [rad/s] (signed, largest |.| in the preview).
  double reference_yaw_rate_radps() const { return reference_yaw_rate_radps_; }
  /// Speed limit turn_margin · ω_cap / κ of the last advance() [m/s] (∞ on a straight).
  double speed_limit_mps() const { return speed_limit_mps_; }

 private:
  struct Stamped {
    int64_t stamp_ns;
    Setpoint setpoint;
  };
  Setpoint interpolate(double tau_ns) const;
  /// Largest yaw rate (signed) and the speed limit of the curvature in [τ, τ + preview].
  void scan_ahead(double tau_ns, double left_capability_radps, double right_capability_radps);

  RetimerConfig config_;
  std::deque<Stamped> history_;
  double tau_ns_{0.0};
  double rate_{1.0};
  double reference_yaw_rate_radps_{0.0};
  double speed_limit_mps_{std::numeric_limits<double>::infinity()};
  int64_t last_now_ns_{0};
  bool have_now_{false};
};

}  // namespace hyfcq::ground_tracker
