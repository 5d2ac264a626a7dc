// hyfcq-scene2pcd: writes the obstacle surfaces of a scenario YAML as a PCD map for the mapper.
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "hyfcq/common/scenario.hpp"
#include "hyfcq/map/pcd_io.hpp"

namespace {

constexpr double kDefaultSpacingM = 0.05;
constexpr double kMinSpacingM = 0.005;

void print_usage(std::ostream& out) {
  out << "Usage: hyfcq-scene2pcd SCENARIO.yaml OUT.pcd [--spacing METRES]\n"
         "\n"
         "Samples the obstacle surfaces of a scenario (boxes and cylinders; not the ground\n"
         "plane) about --spacing apart and writes them as a binary PCD file, the pre-built map\n"
         "format the mapper loads.\n"
         "\n"
         "Options:\n"
         "  --spacing M   surface point spacing [m], default 0.05, at least 0.005\n"
         "  -h, --help    show this help\n";
}

int usage_error(const std::string& message) {
  std::cerr << "hyfcq-scene2pcd: " << message << "\n\n";
  print_usage(std::cerr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  double spacing_m = kDefaultSpacingM;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      print_usage(std::cout);
      return 0;
    }
    if (arg == "--spacing" || arg.rfind("--spacing=", 0) == 0) {
      std::string value;
      if (arg == "--spacing") {
        if (i + 1 >= argc) return usage_error("--spacing needs a value");
        value = argv[++i];
      } else {
        value = arg.substr(std::string("--spacing=").size());
      }
      try {
        std::size_t used = 0;
        spacing_m = std::stod(value, &used);
        if (used != value.size()) throw std::invalid_argument(value);
      } catch (const std::exception&) {
        return usage_error("--spacing: \"" + value + "\" is not a number");
      }
      if (!std::isfinite(spacing_m) || spacing_m < kMinSpacingM) {
        return usage_error("--spacing must be at least " + std::to_string(kMinSpacingM) + " m");
      }
      continue;
    }
    if (arg.size() > 1 && arg[0] == '-') return usage_error("unknown option " + arg);
    positional.push_back(arg);
  }
  if (positional.size() != 2) {
    return usage_error("expected SCENARIO.yaml and OUT.pcd, got " +
                       std::to_string(positional.size()) + " argument(s)");
  }
  const std::string& scenario_path = positional[0];
  const std::string& out_path = positional[1];
  try {
    const hyfcq::Scenario scenario = hyfcq::load_scenario(scenario_path);
    const std::vector<Eigen::Vector3f> points = scenario.surface_points(spacing_m);
    if (points.empty()) {
      std::cerr << "hyfcq-scene2pcd: " << scenario_path
                << ": scenario has no obstacles, nothing to write\n";
      return 1;
    }
    hyfcq::map::save_pcd(out_path, points);
    std::cout << "wrote " << points.size() << " points (" << scenario.boxes.size() << " boxes, "
              << scenario.cylinders.size() << " cylinders, spacing " << spacing_m << " m) to "
              << out_path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "hyfcq-scene2pcd: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
