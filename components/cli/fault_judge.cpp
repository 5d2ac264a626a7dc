#include "fault_judge.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace hyfcq::cli {

int max_in_window(std::vector<double> t, double window_s) {
  std::sort(t.begin(), t.end());
  int best = 0;
  size_t first = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    while (t[i] - t[first] >= window_s) ++first;
    best = std::max(best, static_cast<int>(i - first + 1));
  }
  return best;
}

bool is_progress_state(MissionState s) {
  return s == MissionState::kCrawlTracking || s == MissionState::kFlyTracking || s == MissionState::kGoalReached;
}

bool on_ground_at(const Observed& obs, double t) {
  bool on_ground = true;  // before the first sample the vehicle stands at its start
  for (const auto& s : obs.sim) {
    if (s.t > t) break;
    on_ground = s.on_ground;
  }
  return on_ground;
}

namespace {

/// Detection: the first sign of a reaction within kDetectWindowS after the fault.
void judge_detection(const Observed& obs, Result& res) {
  const double tf = res.fault_s;
  // Signs later than kDetectWindowS after the fault are something else (a landing's watchdog
  // trip after a fault that needed no reaction).
  constexpr double kDetectWindowS = 5.0;
  auto consider = [&res, tf](double t, const std::string& by) {
    if (t >= tf && t - tf <= kDetectWindowS && (res.detect_s < 0 || t - tf < res.detect_s)) {
      res.detect_s = t - tf;
      res.detected_by = by;
    }
  };
  for (const auto& s : obs.status) {
    if (s.t >= tf && s.state == MissionState::kHold) {
      consider(s.t, "mission_status HOLD: " + s.reason);
      break;
    }
  }
  uint64_t trips_before = 0;
  for (const auto& [t, n] : obs.watchdog_trips) {
    if (t < tf) trips_before = n;
    else if (n > trips_before) { consider(t, "bridge watchdog trip"); break; }
  }
  bool offboard_before = false;
  for (const auto& s : obs.sim) {
    if (s.t < tf) offboard_before = s.offboard;
    else if (offboard_before && !s.offboard) { consider(s.t, "vehicle_sim left offboard (failsafe)"); break; }
  }
  for (const auto& [t, what] : obs.stale_reports) {
    if (t >= tf) { consider(t, what); break; }
  }
}

/// Safe state from the deadline until the fault cleared (at least one sample). A fault that
/// cleared before the deadline (a short freeze, a quick restart) owes no safe state, nor does a
/// hold_only_in_air fault that came with the vehicle on the ground.
void judge_safe_state(const Scenario& sc, const Observed& obs, Result& res) {
  const double tf = res.fault_s;
  if (sc.hold && sc.hold_only_in_air && on_ground_at(obs, tf)) {
    res.hold_required = false;
    res.safe_detail = "on the ground at the fault: no safe state owed";
  } else if (sc.hold && res.clear_s >= 0 && res.clear_s < tf + sc.deadline_s) {
    res.safe_detail = "cleared before the deadline";
  } else if (sc.hold) {
    const double from = tf + sc.deadline_s;
    const double to = std::max(from + kMinSafeWindowS, res.clear_s);
    int samples = 0;
    for (const auto& s : obs.sim) {
      if (s.t < from || s.t > to) continue;
      ++samples;
      // At rest is safe anywhere (e.g. a low hover at the start of a take-off); moving in the
      // air must be a slow hover above min_air_z_m.
      const bool ok = s.speed <= sc.max_ground_speed_mps ||
                      (!s.on_ground && s.z >= sc.min_air_z_m && s.speed <= sc.max_air_speed_mps);
      if (!ok && res.safe) {
        res.safe = false;
        std::ostringstream d;
        d << std::fixed << std::setprecision(2) << "at " << s.t - tf << " s after the fault: "
          << (s.on_ground ? "on the ground" : "in the air") << ", speed " << s.speed
          << " m/s, z " << s.z << " m";
        res.safe_detail = d.str();
      }
    }
    if (samples == 0) {
      res.safe = false;
      res.safe_detail = "no ground truth between the deadline and the clearing";
    } else if (res.safe) {
      std::ostringstream d;
      d << samples << " ground-truth samples safe from " << sc.deadline_s << " s after the fault";
      res.safe_detail = d.str();
    }
  }
}

}  // namespace

void judge(const Scenario& sc, const Observed& obs, Result& res) {
  const double tf = res.fault_s;
  res.hold_required = sc.hold;
  if (!obs.sim.empty()) res.collisions = obs.sim.back().collisions;
  res.rates = obs.rates;
  res.unsafe_commands = obs.rates_unsafe;
  res.vehicle_commands = static_cast<int>(obs.vehicle_commands.size());
  res.max_commands_per_s = max_in_window(obs.vehicle_commands, 1.0);
  if (res.triggered) {
    judge_detection(obs, res);
    judge_safe_state(sc, obs, res);
    for (const auto& [t, version] : obs.maps) {
      if (t < tf) ++res.maps_before_fault;
      if (res.clear_s >= 0 && t >= res.clear_s) ++res.maps_after_clear;
    }
    if (res.clear_s >= 0) {
      for (const auto& s : obs.status) {
        if (s.t < res.clear_s) continue;
        if (res.recover_s < 0 && is_progress_state(s.state)) res.recover_s = s.t - res.clear_s;
        if (s.state == MissionState::kGoalReached) res.goal_after_clear = true;
      }
    }
  }
  res.survived = res.collisions == 0 && res.unsafe_commands == 0 && res.crashes == 0 &&
                 res.max_commands_per_s <= kMaxVehicleCommandsPerS &&
                 (!res.hold_required || !res.triggered || res.safe);
  res.recovered = res.launch_exit == 0 && !res.timed_out && res.mission_success &&
                  (!res.triggered || res.clear_s < 0 || res.goal_after_clear);
}

}  // namespace hyfcq::cli
