// Fuzz target: arbitrary YAML text as a component's parameter file, against a declared
// parameter set of every kind (double, int, bool, string with allowed values, double list).
//
// Text that is not YAML is the container's business (it reports "invalid YAML" naming the
// file), so YAML::ParserException ends the run. For YAML, the expected outcome of bad values
// is ParameterError; accepted values must be finite and within their declared ranges. Anything
// else (another exception type, a crash, a sanitizer report) is a bug.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "hyfcq/runtime/params.hpp"

namespace {
using hyfcq::runtime::Parameters;
using hyfcq::runtime::Range;

void expect_in(double value, Range range, const std::string& name) {
  hyfcq::fuzz::expect(std::isfinite(value) && value >= range.min && value <= range.max,
                      "parameter " + name + " accepted out of range");
}

/// A declared set shaped like config/mode_manager.yaml (a seed), plus the other kinds.
void declare_all(Parameters& p) {
  const Range rate{1, 1000};
  expect_in(p.declare_double("rate_hz", 50.0, rate, "Hz", "update rate"), rate, "rate_hz");
  const Range grace{0, 60};
  expect_in(p.declare_double("planner_lost_grace_s", 1.0, grace, "s", "grace"), grace,
            "planner_lost_grace_s");
  const Range any{};
  const double t = p.declare_double("mission_timeout_s", 0.0, any, "s", "unbounded");
  hyfcq::fuzz::expect(std::isfinite(t), "non-finite double accepted");
  const Range retries{0, 10};
  expect_in(static_cast<double>(p.declare_int("max_plan_retries", 2, retries, "-", "retries")),
            retries, "max_plan_retries");
  const Range seed{0, 4294967295.0};
  expect_in(static_cast<double>(p.declare_int("seed", 1, seed, "-", "seed")), seed, "seed");
  p.declare_bool("exit_on_goal_reached", false, "exit");
  p.declare_bool("hold_on_planner_lost", true, "hold");
  const std::string mode = p.declare_string("mode", "ground", "mode", {"ground", "air"});
  hyfcq::fuzz::expect(mode == "ground" || mode == "air", "string outside allowed set accepted");
  p.declare_string("frame_id", "map", "frame");
  const Range bounds{-1000, 1000};
  for (double v : p.declare_doubles("bounds_min_m", {-50, -50, -0.5}, bounds, "m", "min")) {
    expect_in(v, bounds, "bounds_min_m");
  }
  for (double v : p.declare_doubles("bounds_max_m", {50, 50, 5}, bounds, "m", "max")) {
    expect_in(v, bounds, "bounds_max_m");
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const YAML::ParserException&) {
    return 0;
  }
  try {
    Parameters params("fuzz", root, "fuzz_params.yaml");
    declare_all(params);
    params.describe();
    params.check_unknown_keys();
  } catch (const hyfcq::runtime::ParameterError& e) {
    const std::string what = e.what();
    hyfcq::fuzz::expect(what.find("fuzz_params.yaml") != std::string::npos,
                        "ParameterError without the file name: " + what);
  }
  return 0;
}
