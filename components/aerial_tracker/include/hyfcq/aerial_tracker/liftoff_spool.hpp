#pragma once
/// @file Take-off from the ground without trusting the hover-throttle guess.
///
/// On the ground the IMU reads +g whatever the throttle (the ground carries the rest of the
/// weight), so the RLS thrust map learns nothing there. A position law started from a wrong
/// guess sits on the ground while its reference climbs away (guess low) and then overshoots
/// the climb speed once it lifts, or jumps off (guess high). The spool does what a pilot does:
/// it raises the throttle at a fixed rate, level, until the vehicle climbs, and takes the
/// throttle at which it left the ground as the measured hover throttle.
///
///   u(t) = u_0 + r t,  u_0 = start_fraction · u_guess            (capped at max_throttle)
///   lift-off when the filtered vertical speed v̄_z ≥ v_detect on detect_samples samples in a row
///   u_hover ≈ u_detect − r (τ_rise + t_latency),  τ_rise = √(2 v_detect u_detect / (g r))
///
/// Once the thrust passes the weight the excess acceleration grows as g r t / u_hover, so the
/// vertical speed reaches v_detect τ_rise after thrust = weight; t_latency covers the odometry
/// latency and the speed filter. Height is not used: a rise measured from one noisy ground sample
/// is a false lift-off (seen with 1 cm odometry noise: 2 σ of the difference of two samples).
/// If u reaches max_throttle without a lift-off the spool fails
/// (stuck, tethered or overweight) and commands zero throttle: idle on the ground is safe.
/// Pure library: no DDS headers, no clocks.
#include <cstdint>
#include <string>

#include "hyfcq/common/climb_detector.hpp"

namespace hyfcq::aerial_tracker {

/// Spool parameters; the defaults are estimates (see config/aerial_tracker.yaml).
struct LiftoffSpoolConfig {
  double gravity_mps2{9.81};
  double start_fraction{0.7};          ///< u_0 = this · hover-throttle guess, (0, 1]
  double rate_per_s{0.1};              ///< r: throttle rise [1/s]
  double max_throttle{0.8};            ///< no lift-off below this: the spool fails [0..1]
  ClimbDetectorConfig climb{};         ///< lift-off: v_detect = climb.speed_threshold_mps
  double latency_s{0.04};              ///< t_latency: odometry latency + filter lag [s]

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// Where a spool is.
enum class SpoolPhase : uint8_t {
  kIdle = 0,   ///< not started
  kSpooling,   ///< on the ground, throttle rising
  kLifted,     ///< left the ground; measured_hover_throttle() is valid
  kFailed,     ///< max_throttle reached on the ground: zero throttle
};

const char* to_string(SpoolPhase phase);

/// One tick of the mode manager's request, for LiftoffSpool::follow.
struct SpoolRequest {
  bool setpoint_fresh{false};     ///< the aerial setpoint is fresh
  bool requested{false};          ///< it asks for a spool (its liftoff_spool flag, if enabled)
  double hover_guess{0.0};        ///< hover-throttle guess the ramp starts from [0..1]
  double vz_mps{0.0};             ///< vertical speed of the newest odometry [m/s]
  int64_t odometry_stamp_ns{0};   ///< its stamp: one step per new sample
  int64_t now_ns{0};
};

/// What a LiftoffSpool::follow call did.
enum class SpoolEvent : uint8_t {
  kNone = 0,
  kStarted,      ///< a fresh request started a spool
  kLifted,       ///< lift-off: measured_hover_throttle() is valid
  kFailed,       ///< max_throttle reached on the ground: zero throttle
  kEndedStale,   ///< the setpoint went stale while spooling: back to idle, no lift-off
};

/// One take-off spool. Not thread-safe.
class LiftoffSpool {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit LiftoffSpool(const LiftoffSpoolConfig& config = LiftoffSpoolConfig{});

  /// Starts spooling from u_0 = start_fraction · hover_guess at time now_ns.
  void start(double hover_guess, int64_t now_ns);

  /// One step with the vertical speed vz_mps [m/s] of the odometry at now_ns. Returns the throttle to command: the ramp while spooling, 0 once failed; after a
  /// lift-off the caller's law takes over (the return value is then the lift-off throttle).
  double step(double vz_mps, int64_t now_ns);

  /// Follows the mode manager's request, one call per control tick:
  /// - idle: a fresh request starts a spool from hover_guess;
  /// - spooling: one step() per new odometry stamp (the climb filter counts samples, not
  ///   ticks); a stale setpoint ends the spool without a lift-off;
  /// - lifted or failed: a fresh setpoint without the request makes it idle again.
  /// So the request only starts a spool (the climb detection ends it), and a spool never starts
  /// again before the request has dropped: it cannot restart in the air.
  SpoolEvent follow(const SpoolRequest& request);

  /// True while the spool owns the throttle: spooling, or failed (zero throttle).
  bool owns_throttle() const {
    return phase_ == SpoolPhase::kSpooling || phase_ == SpoolPhase::kFailed;
  }

  /// Back to kIdle (a new take-off may start).
  void reset() { phase_ = SpoolPhase::kIdle; }

  SpoolPhase phase() const { return phase_; }
  /// Throttle of the last step [0..1].
  double throttle() const { return throttle_; }
  /// Throttle at which lift-off was detected [0..1] (valid in kLifted).
  double liftoff_throttle() const { return liftoff_throttle_; }
  /// The hover throttle inferred from the lift-off [0..1] (valid in kLifted).
  double measured_hover_throttle() const { return measured_hover_throttle_; }
  const LiftoffSpoolConfig& config() const { return config_; }

 private:
  void lift_off();

  LiftoffSpoolConfig config_;
  SpoolPhase phase_{SpoolPhase::kIdle};
  double start_throttle_{0.0};
  int64_t start_ns_{0};
  int64_t last_step_ns_{0};
  int64_t last_odometry_stamp_ns_{-1};  ///< stamp of the last sample follow() stepped on
  ClimbDetector climb_;
  double throttle_{0.0};
  double liftoff_throttle_{0.0};
  double measured_hover_throttle_{0.0};
};

}  // namespace hyfcq::aerial_tracker
