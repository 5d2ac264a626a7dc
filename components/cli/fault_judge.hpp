#pragma once
// The verdict of one fault-campaign run (hyfcq faults run): what a scenario asks, what the
// observer saw, and the judge that turns the two into survived / recovered, the time to detect
// and the time to recover (the rules are in faults.cpp's file comment). Pure: no DDS, no
// processes, no clocks, so the rules have unit tests (test/fault_judge_test.cpp).
#include <csignal>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hyfcq/common/mission_state.hpp"

namespace hyfcq::cli {

/// One signal of a scenario.
struct FaultAction {
  std::string process;      ///< a process of the deployment, or "recorder"
  int signal{SIGKILL};
  double at_s{-1.0};        ///< seconds after the launch, or
  std::optional<MissionState> when_state;  ///< ... when mission_status first shows this state,
  double delay_s{0.0};      ///< ... plus this
  double duration_s{0.0};   ///< STOP: send CONT after this long
};

struct Scenario {
  std::string name;
  std::string deployment;  ///< absolute path
  double timeout_s{120.0};
  bool record{true};
  bool hold{false};
  /// The safe state is owed only when the vehicle is in the air at the fault (ground truth): an
  /// aerial-tracker fault after the touchdown takes away nothing the landing or the crawl needs.
  bool hold_only_in_air{false};
  double deadline_s{1.5};
  double max_ground_speed_mps{0.1};
  double max_air_speed_mps{0.5};
  double min_air_z_m{0.3};
  std::vector<FaultAction> faults;
};

// ---- what the observer saw (times [s] since the observer started) --------------------------

struct StatusSample {
  double t;
  MissionState state;
  std::string reason;
};
struct SimSample {
  double t;
  double x, y, z, speed;
  bool on_ground, armed, offboard;
  uint32_t collisions;
};
struct Observed {
  std::mutex mutex;
  double t0{0.0};
  std::vector<StatusSample> status;
  std::vector<SimSample> sim;
  std::vector<std::pair<double, uint64_t>> watchdog_trips;  ///< (t, count)
  std::vector<std::pair<double, std::string>> stale_reports;  ///< component "stale" statuses
  uint64_t rates{0}, rates_unsafe{0};
  std::vector<std::pair<double, uint64_t>> maps;  ///< (t, version) of every map received
  std::vector<double> vehicle_commands;  ///< receive time of every fmu/in/vehicle_command
};

/// A run that sends more vehicle_commands than this in any 1 s does not survive (issue 14).
constexpr int kMaxVehicleCommandsPerS = 5;
/// The safe-state window is at least this long: a fault cleared just after the deadline (a
/// restart 2.0 s after a kill, deadline 2.0 s) leaves a window shorter than sim_status's period
/// (20 Hz), which then held no sample and was judged "no ground truth". Extending it can only
/// add samples that must be safe, never drop one [s].
constexpr double kMinSafeWindowS = 0.25;

// ---- the verdict ---------------------------------------------------------------------------

struct Result {
  std::string name;
  bool triggered{false};
  int faults_not_triggered{0};  ///< faults of the scenario never sent: the run fails
  double fault_s{-1}, clear_s{-1};
  int64_t fault_epoch_ns{0};  ///< wall clock of the fault (recordings are stamped on it)
  std::string fault;
  std::string detected_by;
  double detect_s{-1}, recover_s{-1};
  bool safe{true};
  std::string safe_detail;
  uint32_t collisions{0};
  uint64_t rates{0}, unsafe_commands{0};
  int vehicle_commands{0}, max_commands_per_s{0};  ///< to PX4; max in any 1 s window
  int crashes{0};
  std::string crash_detail;
  int launch_exit{-1};
  bool timed_out{false};
  bool interrupted{false};  ///< SIGINT/SIGTERM to the campaign stopped this run
  bool mission_success{false};
  bool goal_after_clear{false};
  bool survived{false}, recovered{false};
  bool hold_required{false};
  std::string recording;
  bool recorder_killed{false};
  std::string recovered_recording;
  int bag_recover_exit{-1};
  std::string bag_info;
  int maps_before_fault{0}, maps_after_clear{0};
  double wall_s{0};
};

/// Maximum number of stamps in any window of `window_s` (stamps in any order).
int max_in_window(std::vector<double> t, double window_s);

/// Tracking or at the goal: the mission makes progress again.
bool is_progress_state(MissionState s);

/// True when the last ground-truth sample at or before t says the vehicle is on the ground.
bool on_ground_at(const Observed& obs, double t);

/// Fills res's verdict (detection, safe state, recovery, survived, recovered) from what the
/// observer saw. res must carry the run's facts already: triggered, fault_s, clear_s, crashes,
/// launch_exit, timed_out, mission_success.
void judge(const Scenario& sc, const Observed& obs, Result& res);

}  // namespace hyfcq::cli
