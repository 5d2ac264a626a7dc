#pragma once
/// @file Parameters of the reference curve, declared identically by reference_player and
/// tracking_recorder (give both the same values; `hyfcq experiment` does).
#include "hyfcq/common/scenario.hpp"
#include "hyfcq/experiments/reference_curve.hpp"
#include "hyfcq/runtime/params.hpp"

namespace hyfcq::experiments {

inline CurveConfig declare_curve(hyfcq::runtime::Parameters& p) {
  CurveConfig c;
  p.bind("shape", c.shape, "reference curve (random: seeded, bounded curvature)",
         {"circle", "lemniscate", "random"});
  p.bind("radius_m", c.radius_m, {0.05, 100.0}, "m", "circle radius (paper: 1.2)");
  p.bind("length_m", c.length_m, {0.05, 100.0}, "m",
         "lemniscate length along its axis (paper: 3.6); random: arc length");
  p.bind("width_m", c.width_m, {0.05, 100.0}, "m", "lemniscate width across (paper: 1.4)");
  p.bind("v_max_mps", c.v_max_mps, {0.01, 5.0}, "m/s",
         "cruise speed (paper: circle 0.8, lemniscate 1.0)");
  p.bind("ramp_s", c.ramp_s, {0.0, 60.0}, "s",
         "raised-cosine speed ramp at the start and at the end");
  p.bind("laps", c.laps, {0.01, 100.0}, "", "times round the closed curve");
  p.bind("lead_in_m", c.lead_in_m, {0.0, 20.0}, "m",
         "straight lead-in / lead-out to reach speed before the curve "
         "(0 = ramp_s ramps on the curve); metrics judge the curve only");
  p.bind("seed", c.seed, {0, 2147483647}, "", "random: seed of the curve (same seed, same curve)");
  p.bind("max_curvature_1pm", c.max_curvature_1pm, {0.01, 10.0}, "1/m",
         "random: bound on |curvature| (1.0 = half of 1/R_min, R_min 0.5 m)");
  p.bind("start_time_s", c.start_time_s, {0.0, 600.0}, "s",
         "the reference starts moving (arming, offboard first)");
  const std::string scenario = p.declare_string("scenario_file", "config/scenarios/open_floor.yaml",
                                                "scenario whose start pose the curve starts from");
  const Scenario s = load_scenario(scenario);
  c.start_xy_m = s.start.position_m.head<2>();
  c.start_yaw_rad = s.start.yaw_rad;
  return c;
}

}  // namespace hyfcq::experiments
