#pragma once
/// @file Online estimate of the throttle → acceleration map, as px4ctrl does it.
///
/// Model: the body-z specific force measured by the IMU is proportional to the commanded
/// collective throttle, a_z = k · u [m/s²], with one unknown k ("thr2acc"). k is tracked by a
/// scalar recursive least-squares filter with forgetting factor ρ²:
///
///   γ = 1 / (ρ² + u P u),  K = γ P u,  k ← k + K (a_z − u k),  P ← (1 − K u) P / ρ²
///
/// started at k = g / hover_throttle_initial, P = initial_covariance, and bounded so the implied
/// hover throttle g / k stays in [hover_throttle_min, hover_throttle_max]. Pure, no clocks.
#include <cstdint>
#include <string>

namespace hyfcq::aerial_tracker {

/// RLS parameters; defaults are px4ctrl's.
struct ThrustEstimatorConfig {
  double gravity_mps2{9.81};             ///< g [m/s²]
  double hover_throttle_initial{0.30};   ///< initial guess of the hover throttle [0..1]
  double forgetting_factor{0.998};       ///< ρ² (px4ctrl's rho2) [-], in (0, 1]
  double initial_covariance{1.0e6};      ///< P at (re)start [(m/s²)² per unit throttle²]
  double max_covariance{1.0e6};          ///< cap on P against wind-up with poor excitation
  double hover_throttle_min{0.1};        ///< lower bound of g / k [0..1]
  double hover_throttle_max{0.8};        ///< upper bound of g / k [0..1]
  double min_throttle_for_update{0.05};  ///< samples with smaller u carry no information [0..1]

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// Scalar RLS estimator of k in a_z = k · u.
class ThrustEstimator {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit ThrustEstimator(const ThrustEstimatorConfig& config = ThrustEstimatorConfig{});

  /// Back to the initial guess (px4ctrl resets on entering hover or takeoff).
  void reset();
  /// Restarts from a measured hover throttle (e.g. the lift-off spool's), clamped to
  /// [hover_throttle_min, hover_throttle_max]; a non-finite value means the initial guess.
  void reset(double hover_throttle);

  /// One RLS step with a throttle u [0..1] and the body-z specific force a_z [m/s²] it caused.
  /// Returns false (and changes nothing) for non-finite input or u < min_throttle_for_update.
  bool update(double throttle, double specific_force_z_mps2);

  /// k [m/s² per unit throttle].
  double thrust_to_acc_mps2() const { return thrust_to_acc_mps2_; }
  /// Implied hover throttle g / k [0..1].
  double hover_throttle() const { return config_.gravity_mps2 / thrust_to_acc_mps2_; }
  double covariance() const { return covariance_; }
  int update_count() const { return update_count_; }
  const ThrustEstimatorConfig& config() const { return config_; }

 private:
  ThrustEstimatorConfig config_;
  double thrust_to_acc_mps2_{0.0};
  double covariance_{0.0};
  int update_count_{0};
};

}  // namespace hyfcq::aerial_tracker
