#pragma once
/// @file Online identification of the crawl throttle → forward-speed map V = a·F_thr + b
/// (paper Sect. V-A gives a = 6.838 m/s, b = 0.0016 m/s from an offline regression on its robot;
/// a different floor, battery or wheel wear changes it). Pure library: no clocks, no DDS.
///
/// Only the slope a is estimated; the offset b stays at its prior. On the paper's curves the
/// throttle stays in a narrow band (≈ 0.08–0.15), where a and b cannot be told apart (the
/// regressors (F, 1) are nearly collinear), and the paper's b is negligible anyway.
///
/// Scalar recursive least squares with forgetting factor ρ (same form as the aerial tracker's
/// thrust estimator, components/aerial_tracker thrust_estimator.hpp):
///
///   y = V - b,  r = y - a F,  γ = 1 / (ρ + F P F),  K = γ P F,  a ← a + K r,
///   P ← min((1 - K F) P / ρ, max_covariance)
///
/// Guards:
///  - pairing: the speed measured at time t is caused by the throttle filtered through the
///    crawler's speed lag, so the estimator keeps a first-order lag F_lag (time constant
///    speed_time_constant_s) of the commanded throttle and pairs a measurement stamped t with
///    F_lag(t) (looked up in a short history; stamps older than the history are refused);
///  - quasi-steady state: a pair is used only if the commanded throttle stayed within
///    steady_throttle_tolerance (relative, of F_lag) over the last steady_window_s before t, and
///    F_lag ≥ min_throttle_for_update (no excitation → no update, so P cannot wind up);
///  - outliers: |r| > outlier_speed_mps is refused; the outlier_reset_count-th refusal in a row
///    is taken to mean that the map really changed: P is reset to its initial value and that
///    sample is used, so a moves most of the way at once and the next samples pass the gate;
///  - bounds: a is clamped to [speed_per_throttle_min_mps, speed_per_throttle_max_mps], P to
///    max_covariance; non-finite input is refused; a and P are never NaN.
///
/// The same estimator identifies the yaw-rate effectiveness k_ψ of the improved law (measured
/// yaw rate ≈ k_ψ · commanded yaw rate lagged; skid-steer slip makes k_ψ < 1): "throttle" is
/// then the commanded yaw rate [rad/s], "speed" the measured one, b = 0, and the excitation and
/// steadiness gates use |F_lag| (a yaw rate has either sign; a throttle is never negative, so
/// the speed map is unchanged). yaw_gain_estimator_config() maps its parameters.
#include <cstdint>
#include <deque>
#include <string>

namespace hyfcq::ground_tracker {

/// Estimator parameters. Defaults: prior = the paper's map; the rest est. (tuned on the paper's
/// circle and lemniscate in vehicle_sim with a mismatched crawl model, README).
struct SpeedMapEstimatorConfig {
  double prior_speed_per_throttle_mps{6.838};  ///< a at (re)start (paper's regression) [m/s]
  double speed_offset_mps{0.0016};             ///< b, not estimated (paper's regression) [m/s]
  double speed_per_throttle_min_mps{3.0};      ///< lower bound on a (est. -55 % of the prior)
  double speed_per_throttle_max_mps{12.0};     ///< upper bound on a (est. +75 % of the prior)
  /// ρ per accepted sample (100 Hz odometry: memory 1 / (1 - ρ) = 500 samples ≈ 5 s) [-].
  double forgetting_factor{0.998};
  double initial_covariance{50.0};             ///< P at (re)start [1/throttle²], est.
  double max_covariance{100.0};                ///< cap on P [1/throttle²], est.
  double min_throttle_for_update{0.03};        ///< F_lag below: no information (V ≈ 0.2 m/s)
  double speed_time_constant_s{0.2};           ///< crawler speed lag used for F_lag [s], est.
  double steady_window_s{0.3};                 ///< throttle must have been steady this long [s]
  double steady_throttle_tolerance{0.6};       ///< allowed (max - min) / F_lag in the window [-]
  double max_measurement_age_s{0.5};           ///< throttle history kept behind the newest [s]
  double outlier_speed_mps{0.3};               ///< |residual| above: refused [m/s], est.
  int outlier_reset_count{50};                 ///< refusals in a row that reset P [-]

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// Why a measurement was or was not used.
enum class SpeedSampleVerdict : uint8_t {
  kUsed = 0,
  kNonFinite,       ///< NaN/Inf speed or stamp ordering broken
  kNoHistory,       ///< stamp outside the kept throttle history
  kLowThrottle,     ///< F_lag < min_throttle_for_update (no excitation)
  kNotSteady,       ///< throttle changed too much within steady_window_s
  kOutlier,         ///< |residual| > outlier_speed_mps
};

const char* to_string(SpeedSampleVerdict verdict);

/// RLS estimator of the crawl map slope, fed with commanded throttles and measured speeds.
class SpeedMapEstimator {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit SpeedMapEstimator(const SpeedMapEstimatorConfig& config = SpeedMapEstimatorConfig{});

  /// Back to the prior (estimate, covariance, history, counters).
  void reset();

  /// The throttle commanded at t_ns (call once per control tick, stamps increasing). Non-finite
  /// or out-of-order input is ignored (returns false).
  bool record_command(int64_t t_ns, double throttle);

  /// A forward-speed measurement [m/s] of the state at stamp_ns (the time the speed was
  /// measured, not received). Returns whether (and why not) it updated the estimate.
  SpeedSampleVerdict add_measurement(int64_t stamp_ns, double forward_speed_mps);

  /// One RLS step on a ready pair (lagged throttle F, speed V); the gates on F, |r| and
  /// finiteness apply, the pairing/steadiness gates do not. Exposed for tests and other users.
  SpeedSampleVerdict update(double lagged_throttle, double forward_speed_mps);

  /// a [m/s per unit throttle].
  double speed_per_throttle_mps() const { return slope_mps_; }
  /// b [m/s] (the prior; not estimated).
  double speed_offset_mps() const { return config_.speed_offset_mps; }
  double covariance() const { return covariance_; }
  uint64_t used_count() const { return used_; }
  uint64_t refused_count() const { return refused_; }
  uint64_t covariance_resets() const { return covariance_resets_; }
  const SpeedMapEstimatorConfig& config() const { return config_; }

 private:
  struct Entry {
    int64_t t_ns;
    double throttle;      ///< commanded
    double lagged;        ///< F_lag after this command took effect
  };
  SpeedSampleVerdict refuse(SpeedSampleVerdict verdict);

  SpeedMapEstimatorConfig config_;
  double slope_mps_{0.0};
  double covariance_{0.0};
  double lagged_throttle_{0.0};
  std::deque<Entry> history_;
  int outliers_in_row_{0};
  uint64_t used_{0};
  uint64_t refused_{0};
  uint64_t covariance_resets_{0};
};

/// Parameters of the yaw-rate effectiveness estimator (a SpeedMapEstimator with
/// u = commanded yaw rate, y = measured yaw rate, y ≈ k_ψ u_lag). Defaults est.: the bounds
/// cover vehicle_sim's `harsh` profile (0.5–0.75) with margin; the lag is the middle of its
/// crawl yaw-rate time constants.
struct YawGainEstimatorConfig {
  double prior_gain{1.0};                 ///< k_ψ at (re)start: the tracks turn as commanded [-]
  double gain_min{0.3};                   ///< lower bound on k_ψ [-], est.
  double gain_max{1.5};                   ///< upper bound on k_ψ [-], est.
  double forgetting_factor{0.998};        ///< ρ per accepted sample (≈ 5 s at 100 Hz) [-]
  double initial_covariance{1.0};         ///< P at (re)start [s²/rad²], est. (P u² ≈ 0.5 at 0.7 rad/s)
  double max_covariance{2.0};             ///< cap on P [s²/rad²], est.
  double min_yaw_rate_radps{0.2};         ///< |lagged command| below: no update [rad/s], est.
  double yaw_rate_time_constant_s{0.2};   ///< yaw-rate lag that pairs command and measurement [s]
  double steady_window_s{0.3};            ///< command must have been steady this long [s]
  double steady_tolerance{0.6};           ///< allowed (max - min) / |lagged command| [-]
  double max_measurement_age_s{0.5};      ///< command history kept behind the newest [s]
  double outlier_radps{0.6};              ///< |yaw-rate residual| above: refused [rad/s], est.
  int outlier_reset_count{50};            ///< refusals in a row that reset P [-]
};

/// The SpeedMapEstimatorConfig that makes a SpeedMapEstimator identify k_ψ.
SpeedMapEstimatorConfig yaw_gain_estimator_config(const YawGainEstimatorConfig& config);

}  // namespace hyfcq::ground_tracker
