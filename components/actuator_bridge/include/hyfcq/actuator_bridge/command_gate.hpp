#pragma once
/// @file Command gate and watchdog between the active tracker and PX4 (pure, time driven).
///
/// The gate is the last check before the actuators:
/// - `submit()` validates a tracker command (finite, throttle in [0, 1], rates within limits,
///   stamp not in the future) and keeps the last valid one; rejections are counted by reason;
/// - `step()` turns the last valid command into a PX4 rates setpoint (FRD, thrust along -z),
///   clamping throttle to the mode's limit (crawl 0.2, flight [0, 1]), or, when the command is
///   stale (older than `stale_timeout_ns`) or missing:
///   - on the ground: zero throttle and zero rates;
///   - in the air: a latched fault and a bounded fallback, because PX4 v1.14 refuses Hold
///     (AUTO_LOITER) without a global position (the indoor case) and does not publish
///     vehicle_command_ack over uXRCE-DDS, so the outcome is read from nav_state:
///     1. at once: a Hold request (DO_SET_MODE AUTO.LOITER), repeated every
///        `hold_retry_interval_ns` while PX4 still reports OFFBOARD, and `stop_offboard_stream`
///        while the commands are stale, so that PX4's own offboard-loss failsafe
///        (COM_OF_LOSS_T -> COM_OBL_RC_ACT) acts even if every command is lost or refused;
///     2. PX4 still in OFFBOARD `hold_fallback_timeout_ns` after the first request: AUTO_LAND
///        (NAV_LAND), repeated every `land_retry_interval_ns` while PX4 stays in OFFBOARD.
///     Commands stop as soon as PX4 leaves OFFBOARD (it holds, lands, or a pilot took over),
///     so the gate never fights the pilot.
/// - the latch is released (`released` in the output; the glue re-runs the offboard handshake)
///   on the ground by the first fresh command, and in the air only with hysteresis: the
///   command stream has been fresh for `reengage_settle_ns`, PX4 is armed, and the last
///   release is at least `reengage_min_interval_ns` ago. So a command backlog after a stall
///   (old stamps: stale) or a flapping stream cannot toggle hold / re-engage.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "hyfcq/px4/px4_types.hpp"

namespace hyfcq::actuator_bridge {

/// Locomotion mode of the vehicle.
enum class LocomotionMode : uint8_t { kCrawl = 0, kFly = 1 };

/// The active tracker's command (hyfcq frames).
struct TrackerCommand {
  double throttle{0.0};                                          ///< normalized [0, 1]
  Eigen::Vector3d body_rates_flu_radps{Eigen::Vector3d::Zero()};  ///< body FLU [rad/s]
  int64_t stamp_ns{0};                                           ///< command time [ns]
};

/// Vehicle state the gate needs.
struct VehicleCondition {
  LocomotionMode mode{LocomotionMode::kCrawl};
  bool in_air{false};  ///< PX4's landed detector (or the mode manager) says airborne
  /// PX4 reports nav_state OFFBOARD (true when unknown). Hold requests are sent only while PX4
  /// is still in OFFBOARD, i.e. still flying our (stale) setpoints: once it holds, or a pilot
  /// has switched to another mode, the gate stops asking, so it never fights the pilot.
  bool px4_offboard{true};
  /// PX4 reports ARMED (true when unknown). An in-air re-engage needs it.
  bool px4_armed{true};
};

/// Why a submitted command was rejected.
enum class RejectReason : uint8_t {
  kNonFinite = 0,       ///< NaN/inf in throttle, rates or an invalid stamp
  kThrottleOutOfRange,  ///< throttle outside [0, 1]
  kRateOutOfRange,      ///< |rate| above max_body_rate_radps on some axis
  kStampInFuture,       ///< stamp more than max_future_ns ahead of now
  kStampOutOfOrder,     ///< stamp older than the last accepted command
};
constexpr int kRejectReasonCount = 5;

/// Printable name of a reject reason.
const char* to_string(RejectReason reason);

/// What the gate asks the glue to do this step.
enum class GateAction : uint8_t {
  kSendRates = 0,   ///< publish `rates` (may be a zero setpoint)
  kRequestHold,     ///< publish `hold_command` (Hold request; no rates setpoint)
  kRequestLand,     ///< publish `hold_command` (the AUTO_LAND fallback; no rates setpoint)
  kNone,            ///< hold requested (or PX4 not in OFFBOARD): publish no setpoint
};

/// Gate status, for the status topic.
enum class GateStatus : uint8_t {
  kOk = 0,           ///< fresh command forwarded
  kClamped,          ///< fresh command forwarded with throttle clamped to the mode limit
  kNoCommand,        ///< on the ground, no valid command yet: zero output
  kStaleOnGround,    ///< on the ground, command stale: zero output
  kStaleInAir,       ///< in the air, command stale or missing: fault latched, hold requested
                     ///< while PX4 is in OFFBOARD
};

/// Printable name of a gate status.
const char* to_string(GateStatus status);

/// Gate configuration.
struct CommandGateConfig {
  int64_t stale_timeout_ns{100'000'000};       ///< command older than this is stale
  double crawl_throttle_max{0.2};              ///< throttle clamp in crawl mode
  double flight_throttle_max{1.0};             ///< throttle clamp in flight
  double max_body_rate_radps{12.0};            ///< reject |rate| above this on any axis
  int64_t max_future_ns{50'000'000};           ///< tolerated stamp lead over `now`
  int64_t hold_retry_interval_ns{300'000'000};  ///< hold request repetition while stale
  /// PX4 still in OFFBOARD this long after the first hold request -> AUTO_LAND. Longer than
  /// one vehicle_status period (PX4 v1.14: 2 Hz + on change), so an accepted Hold is seen.
  int64_t hold_fallback_timeout_ns{600'000'000};
  int64_t land_retry_interval_ns{500'000'000};  ///< land request repetition while in OFFBOARD
  int64_t reengage_settle_ns{1'000'000'000};    ///< fresh stream needed before an air release
  int64_t reengage_min_interval_ns{5'000'000'000};  ///< at most one air release per this
};

/// Counters, for the status topic.
struct CommandGateStats {
  uint64_t accepted{0};
  std::array<uint64_t, kRejectReasonCount> rejected{};  ///< indexed by RejectReason
  uint64_t clamped{0};
  uint64_t stale_steps{0};      ///< steps that found the command stale or missing
  uint64_t hold_requests{0};    ///< hold commands emitted
  uint64_t land_requests{0};    ///< AUTO_LAND fallback commands emitted
  uint64_t releases{0};         ///< hold latch releases (re-engage requests)
  uint64_t rejected_total() const;
};

/// Result of one gate step.
struct GateOutput {
  GateAction action{GateAction::kSendRates};
  GateStatus status{GateStatus::kNoCommand};
  px4::VehicleRatesSetpoint rates{};     ///< valid when action == kSendRates
  px4::VehicleCommand hold_command{};    ///< valid when action == kRequestHold / kRequestLand
  bool fault{false};                     ///< hold latched (watchdog fired in the air)
  /// Stop the OffboardControlMode heartbeat (in-air hold latched), so PX4's offboard-loss
  /// failsafe takes over whatever happens to the commands.
  bool stop_offboard_stream{false};
  bool released{false};  ///< the hold latch was released this step: re-run the handshake
};

/// Command gate + watchdog. Not thread-safe (one executor per component).
class CommandGate {
 public:
  explicit CommandGate(CommandGateConfig config = {});

  /// Validates and stores a tracker command received at `now_ns`.
  /// @returns std::nullopt when accepted, else the reason (also counted in stats()).
  std::optional<RejectReason> submit(const TrackerCommand& command, int64_t now_ns);

  /// Computes what to send to PX4 at `now_ns`.
  GateOutput step(const VehicleCondition& vehicle, int64_t now_ns);

  /// Clears a latched hold fault at once (no hysteresis; e.g. an operator decision).
  void clear_hold();
  /// Latches the hold without a request (PX4 already left OFFBOARD because of this bridge's
  /// own heartbeat gap, e.g. a stall): the release rules above then decide the re-engage.
  void latch_hold(int64_t now_ns);
  bool hold_latched() const { return hold_latched_; }

  const CommandGateStats& stats() const { return stats_; }
  const CommandGateConfig& config() const { return config_; }

 private:
  GateOutput hold_output(const VehicleCondition& vehicle, int64_t now_ns, bool fresh);

  CommandGateConfig config_;
  CommandGateStats stats_;
  std::optional<TrackerCommand> last_;
  bool hold_latched_{false};
  int64_t hold_since_ns_{0};
  int64_t last_hold_request_ns_{0};
  int64_t last_land_request_ns_{0};
  bool land_requested_{false};
  int64_t fresh_since_ns_{-1};
  int64_t last_release_ns_{-1};
};

/// The hold request: DO_SET_MODE with custom main mode AUTO, sub mode LOITER (PX4 "Hold").
px4::VehicleCommand make_hold_command(uint64_t timestamp_us);
/// The land request: NAV_LAND (21), accepted by PX4 without a global position.
px4::VehicleCommand make_land_command(uint64_t timestamp_us);

}  // namespace hyfcq::actuator_bridge
