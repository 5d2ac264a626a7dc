#pragma once
/// @file PX4 offboard handshake sequencer (pure, time driven).
///
/// PX4 accepts OFFBOARD only after an OffboardControlMode stream of more than 2 Hz has run for
/// about 1 s, and leaves it (COM_OF_LOSS_T) when the stream stops. The sequencer:
/// 1. streams OffboardControlMode{body_rate = true} every `stream_period_ns` (default 10 Hz);
/// 2. once `setpoints_before_request` setpoints were streamed and PX4 status is fresh, and if
///    `auto_arm`: sends DO_SET_MODE(176, param1 = 1, param2 = 6 OFFBOARD), then
///    ARM_DISARM(400, param1 = 1), with target/source system/component 1, from_external;
/// 3. repeats whatever PX4 status does not yet confirm every `retry_interval_ns`, at most
///    `max_attempts` times (then kFailed);
/// 4. in kActive (OFFBOARD and ARMED), if PX4 leaves OFFBOARD or disarms (pilot take-over,
///    failsafe), it does NOT fight back: kPreempted until `restart()`;
/// 5. when PX4 status is lost (no sample for `status_timeout_ns`) it keeps streaming, and when
///    status comes back it re-handshakes from step 1 (counter reset).
/// When `offboard_wanted` is false in step() (e.g. the command gate latched a hold) it sends no
/// commands, and drops from kRequesting/kActive to kSuspended; when `stream_wanted` is false it
/// also stops the OffboardControlMode stream (so PX4's offboard-loss failsafe acts). A restart
/// after the stream stopped needs the full warm-up again (PX4 wants ~1 s of stream).
#include <cstdint>
#include <optional>
#include <vector>

#include "hyfcq/px4/px4_types.hpp"

namespace hyfcq::actuator_bridge {

/// Sequencer state.
enum class OffboardState : uint8_t {
  kNoStatus = 0,  ///< no fresh PX4 status yet (or lost): streaming only
  kWarmup,        ///< streaming before the first request
  kRequesting,    ///< mode/arm sent, waiting for PX4 to confirm
  kActive,        ///< PX4 reports OFFBOARD and ARMED
  kWaitingPilot,  ///< auto_arm off: streaming; the pilot switches and arms
  kPreempted,     ///< PX4 left OFFBOARD/ARMED after kActive; not fighting it
  kFailed,        ///< max_attempts requests without confirmation
  kSuspended,     ///< offboard not wanted by the caller
};

/// Printable name.
const char* to_string(OffboardState state);

/// Configuration.
struct OffboardSequencerConfig {
  int64_t stream_period_ns{100'000'000};     ///< OffboardControlMode period (10 Hz)
  int setpoints_before_request{10};          ///< stream length before switching (~1 s)
  bool auto_arm{true};                       ///< send DO_SET_MODE + ARM ourselves
  int64_t retry_interval_ns{1'000'000'000};  ///< re-send unconfirmed commands after this
  int max_attempts{5};                       ///< request rounds before kFailed (0 = unlimited)
  /// PX4 v1.14 publishes VehicleStatus at 2 Hz (+ on change): 2 s = three lost best-effort
  /// samples in a row before the link counts as lost.
  int64_t status_timeout_ns{2'000'000'000};
  uint8_t target_system{1};
  uint8_t target_component{1};
  uint8_t source_system{1};
  uint8_t source_component{1};
};

/// Result of a step: what to publish now.
struct OffboardStep {
  std::optional<px4::OffboardControlMode> control_mode;  ///< publish when set
  std::vector<px4::VehicleCommand> commands;            ///< publish in order
  OffboardState state{OffboardState::kNoStatus};
};

/// Counters, for the status topic.
struct OffboardStats {
  uint64_t control_modes_sent{0};
  uint64_t mode_requests{0};
  uint64_t arm_requests{0};
  uint64_t handshakes_started{0};
  uint64_t status_losses{0};
  uint64_t stream_pauses{0};  ///< times the stream was stopped on request
};

/// The handshake sequencer. Call on_status() for each VehicleStatus, step() from a timer
/// running at least as fast as the stream period.
class OffboardSequencer {
 public:
  explicit OffboardSequencer(OffboardSequencerConfig config = {});

  /// Records a PX4 VehicleStatus received at `now_ns`.
  void on_status(const px4::VehicleStatus& status, int64_t now_ns);

  /// Advances the sequencer to `now_ns`.
  OffboardStep step(int64_t now_ns, bool offboard_wanted = true, bool stream_wanted = true);

  /// Starts a new handshake (after kPreempted, kFailed or kSuspended); a stream that ran
  /// without a gap before counts towards the warm-up.
  void restart();

  OffboardState state() const { return state_; }
  const OffboardStats& stats() const { return stats_; }

  /// Builds a VehicleCommand with this sequencer's addressing.
  px4::VehicleCommand make_command(uint32_t command, float param1, float param2,
                                   int64_t now_ns) const;

 private:
  bool status_fresh(int64_t now_ns) const;
  bool px4_offboard() const { return last_status_.nav_state == px4::kNavStateOffboard; }
  bool px4_armed() const { return last_status_.arming_state == px4::kArmingStateArmed; }
  void send_requests(int64_t now_ns, OffboardStep* out);

  OffboardSequencerConfig config_;
  OffboardStats stats_;
  OffboardState state_{OffboardState::kNoStatus};
  px4::VehicleStatus last_status_{};
  std::optional<int64_t> last_status_ns_;
  std::optional<int64_t> last_stream_ns_;
  int streamed_since_start_{0};
  int attempts_{0};
  int64_t last_request_ns_{0};
  bool streaming_{true};
  bool keep_stream_count_{false};
};

}  // namespace hyfcq::actuator_bridge
