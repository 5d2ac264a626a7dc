#pragma once
/// @file Plausibility gate for odometry samples at a component boundary (issue 8). Pure: no DDS
/// headers, no clock (time comes in as arguments).
///
/// A sample is accepted only if, in this order:
///  1. every field is finite                                          (else kNonFinite)
///  2. | ‖q‖ − 1 | ≤ quaternion_norm_tolerance                        (else kBadQuaternion)
///  3. its stamp is ≤ now + max_future_s                              (else kFromTheFuture)
///  4. its stamp is newer than the last accepted one                  (else kDuplicate if equal,
///                                                                          kOutOfOrder if older)
///  5. ‖v‖ ≤ max_speed_mps                                            (else kTooFast)
///  6. ‖p − p_last‖ ≤ max_speed_mps · (t − t_last) + jump_margin_m     (else kJump)
///
/// Step 6 is what catches corrupted-but-finite samples (a 40 m step with valid floats). So that a
/// real relocation cannot lock the gate out forever, the gate re-anchors on the new position
/// (kAcceptedReanchored) when the estimator says it reset (reset_counter changed), or when
/// `reanchor_after` consecutive samples rejected as jumps agree with each other (each within the
/// step-6 bound of the previous one). A lone corrupted sample never re-anchors it.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace hyfcq {

/// Limits of the odometry gate. Defaults suit the HyFCQ (a 1-2 m/s robot, odometry at 100 Hz).
struct OdometryGateConfig {
  double max_future_s{0.05};              ///< stamps further ahead of `now` are refused [s]
  double max_speed_mps{10.0};             ///< physical speed bound (reported and implied) [m/s]
  double jump_margin_m{0.3};              ///< position step allowed beyond max_speed · dt [m]
  double quaternion_norm_tolerance{0.05}; ///< allowed | ‖q‖ − 1 | [-]
  int reanchor_after{5};                  ///< consecutive agreeing jumps that re-anchor the gate
};

/// One odometry sample in the library's terms (world frame, quaternion w, x, y, z).
struct OdometrySample {
  int64_t stamp_ns{0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector4d orientation_wxyz{1.0, 0.0, 0.0, 0.0};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d angular_velocity_radps{Eigen::Vector3d::Zero()};
  uint8_t reset_counter{0};
};

/// Verdict of OdometryGate::check (the accepted ones first).
enum class OdometryVerdict : uint8_t {
  kAccepted = 0,
  kAcceptedReanchored,  ///< accepted although it jumped: estimator reset or a consistent stream
  kNonFinite,
  kBadQuaternion,
  kFromTheFuture,
  kDuplicate,
  kOutOfOrder,
  kTooFast,
  kJump,
  kCount  ///< number of verdicts (not a verdict)
};

/// True for kAccepted and kAcceptedReanchored.
constexpr bool is_accepted(OdometryVerdict v) {
  return v == OdometryVerdict::kAccepted || v == OdometryVerdict::kAcceptedReanchored;
}

/// Short snake_case name ("accepted", "jump", ...), usable as a counter name.
const char* to_string(OdometryVerdict verdict);

/// The gate; one per receiving component. Not thread-safe (call from one callback group).
class OdometryGate {
 public:
  explicit OdometryGate(const OdometryGateConfig& config = OdometryGateConfig{});

  /// Judges `sample` received at `now_ns`, counts the verdict, and on acceptance makes it the
  /// reference for the next check.
  OdometryVerdict check(const OdometrySample& sample, int64_t now_ns);

  /// How many samples got `verdict` so far.
  uint64_t count(OdometryVerdict verdict) const {
    return counts_[static_cast<size_t>(verdict)];
  }
  /// Samples rejected for any reason.
  uint64_t rejected() const;
  /// Human-readable reason for the most recent rejection ("" if none yet), with the numbers
  /// ("position jumped 40.02 m in 0.010 s (limit 0.40 m)").
  const std::string& last_reason() const { return last_reason_; }
  /// The last accepted sample, if any.
  const std::optional<OdometrySample>& last_accepted() const { return last_; }
  /// Forgets the reference (e.g. after a long outage the next sample is taken as is).
  void reset() {
    last_.reset();
    candidate_.reset();
    candidate_count_ = 0;
  }
  const OdometryGateConfig& config() const { return config_; }

 private:
  OdometryVerdict reject(OdometryVerdict verdict);
  double step_bound_m(int64_t dt_ns) const;

  OdometryGateConfig config_;
  std::optional<OdometrySample> last_;       ///< reference: last accepted sample
  std::optional<OdometrySample> candidate_;  ///< last sample rejected as a jump
  int candidate_count_{0};                   ///< consecutive agreeing jumps so far
  std::array<uint64_t, static_cast<size_t>(OdometryVerdict::kCount)> counts_{};
  std::string last_reason_;
};

}  // namespace hyfcq
