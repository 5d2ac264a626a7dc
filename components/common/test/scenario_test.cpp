#include "hyfcq/common/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <queue>
#include <string>
#include <vector>

namespace hyfcq {
namespace {

constexpr double kTol = 1e-9;

/// config/scenarios/ of the source tree: HYFCQ_SOURCE_DIR (set by ctest) or derived from __FILE__.
std::string scenario_dir() {
  if (const char* src = std::getenv("HYFCQ_SOURCE_DIR")) {
    const std::string dir = std::string(src) + "/config/scenarios/";
    if (std::ifstream(dir + "README.md")) return dir;
  }
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/components/")) + "/config/scenarios/";
}

Scenario one_box() {
  Scenario s;
  s.name = "one_box";
  BoxObstacle b;
  b.min_corner_m = Eigen::Vector3d(1.0, -1.0, 0.0);
  b.max_corner_m = Eigen::Vector3d(2.0, 1.0, 1.0);
  s.boxes.push_back(b);
  return s;
}

Scenario one_cylinder() {
  Scenario s;
  s.name = "one_cylinder";
  CylinderObstacle c;
  c.center_xy_m = Eigen::Vector2d(3.0, 0.0);
  c.radius_m = 0.5;
  c.z_min_m = 0.0;
  c.z_max_m = 2.0;
  s.cylinders.push_back(c);
  return s;
}

std::string expect_parse_error(const std::string& yaml) {
  try {
    parse_scenario(yaml, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return {};
}

const char* const kMinimal = R"(
name: t
bounds: {min_m: [-5, -5, 0], max_m: [5, 5, 3]}
start: {position_m: [0, 0, 0], yaw_rad: 0.5}
)";

// ------------------------------------------------------------------------------ distances

TEST(ScenarioDistance, InfiniteWithoutObstacles) {
  Scenario s;
  EXPECT_TRUE(std::isinf(s.obstacle_distance(Eigen::Vector3d::Zero())));
  EXPECT_FALSE(s.collides(Eigen::Vector3d::Zero(), 100.0));
}

TEST(ScenarioDistance, BoxExactOutsideInsideAndAtCorner) {
  const Scenario s = one_box();
  EXPECT_NEAR(s.obstacle_distance({0.0, 0.0, 0.5}), 1.0, kTol);             // face
  EXPECT_NEAR(s.obstacle_distance({1.5, 0.0, 3.0}), 2.0, kTol);             // above
  EXPECT_NEAR(s.obstacle_distance({3.0, 2.0, 0.5}), std::sqrt(2.0), kTol);  // edge
  EXPECT_NEAR(s.obstacle_distance({3.0, 2.0, 2.0}), std::sqrt(3.0), kTol);  // corner
  EXPECT_NEAR(s.obstacle_distance({1.5, 0.0, 0.5}), -0.5, kTol);  // inside, nearest face x/z
  EXPECT_NEAR(s.obstacle_distance({1.9, 0.0, 0.5}), -0.1, kTol);
}

TEST(ScenarioDistance, CylinderExactRadialAxialAndRim) {
  const Scenario s = one_cylinder();
  EXPECT_NEAR(s.obstacle_distance({3.0, 2.0, 1.0}), 1.5, kTol);
  EXPECT_NEAR(s.obstacle_distance({3.0, 0.0, 2.7}), 0.7, kTol);
  EXPECT_NEAR(s.obstacle_distance({3.0, 1.5, 3.0}), std::hypot(1.0, 1.0), kTol);  // rim
  EXPECT_NEAR(s.obstacle_distance({3.0, 0.0, 1.0}), -0.5, kTol);
  EXPECT_NEAR(s.obstacle_distance({3.0, 0.0, 1.9}), -0.1, kTol);
}

TEST(ScenarioDistance, CollidesUsesSphereRadius) {
  const Scenario s = one_box();
  EXPECT_FALSE(s.collides({0.0, 0.0, 0.5}, 0.9));
  EXPECT_TRUE(s.collides({0.0, 0.0, 0.5}, 1.1));
  EXPECT_TRUE(s.collides({1.5, 0.0, 0.5}, 0.0));
}

// ------------------------------------------------------------------------------ ray casts

TEST(ScenarioRayCast, BoxSlabFrontFaceAndMisses) {
  const Scenario s = one_box();
  const auto hit = s.ray_cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 1.0, kTol);
  EXPECT_FALSE(s.ray_cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 0.9));    // out of range
  EXPECT_FALSE(s.ray_cast({0.0, 0.0, 0.5}, {-1.0, 0.0, 0.0}, 10.0));  // behind
  EXPECT_FALSE(s.ray_cast({0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}, 10.0));   // passes above
  const Eigen::Vector3d diag = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const auto oblique = s.ray_cast({0.0, -0.5, 0.5}, diag, 10.0);
  ASSERT_TRUE(oblique);
  EXPECT_NEAR(*oblique, std::sqrt(2.0), kTol);
  const auto inside = s.ray_cast({1.5, 0.0, 0.5}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(inside);
  EXPECT_NEAR(*inside, 0.0, kTol);
}

TEST(ScenarioRayCast, BoxTopFromAbove) {
  const Scenario s = one_box();
  const auto hit = s.ray_cast({1.5, 0.0, 3.0}, {0.0, 0.0, -1.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 2.0, kTol);
}

TEST(ScenarioRayCast, CylinderSideAndCap) {
  const Scenario s = one_cylinder();
  const auto side = s.ray_cast({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(side);
  EXPECT_NEAR(*side, 2.5, kTol);
  // Off-axis: chord at y = 0.3 hits at x = 3 - sqrt(0.25 - 0.09) = 2.6.
  const auto chord = s.ray_cast({0.0, 0.3, 1.0}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(chord);
  EXPECT_NEAR(*chord, 2.6, kTol);
  const auto cap = s.ray_cast({3.2, 0.0, 5.0}, {0.0, 0.0, -1.0}, 10.0);
  ASSERT_TRUE(cap);
  EXPECT_NEAR(*cap, 3.0, kTol);
  EXPECT_FALSE(s.ray_cast({0.0, 0.6, 1.0}, {1.0, 0.0, 0.0}, 10.0));  // passes beside
  // Slanted ray entering through the top cap.
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  const auto slanted = s.ray_cast({0.5, 0.0, 4.5}, dir, 10.0);  // z = 2 at x = 3.0
  ASSERT_TRUE(slanted);
  EXPECT_NEAR(*slanted, 2.5 * std::sqrt(2.0), kTol);
}

TEST(ScenarioRayCast, GroundPlaneAndNearestHitWins) {
  Scenario s;
  const Eigen::Vector3d down = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  const auto ground = s.ray_cast({0.0, 0.0, 1.0}, down, 10.0);
  ASSERT_TRUE(ground);
  EXPECT_NEAR(*ground, std::sqrt(2.0), kTol);
  EXPECT_FALSE(s.ray_cast({0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, 10.0));
  // Box in front of the cylinder: the box wins.
  Scenario both = one_cylinder();
  both.boxes = one_box().boxes;
  const auto hit = both.ray_cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 1.0, kTol);
}

TEST(ScenarioRayCast, AgreesWithDistanceField) {
  // Marching along the ray: the surface is where the signed distance changes sign.
  Scenario s = one_box();
  s.cylinders = one_cylinder().cylinders;
  for (int k = 0; k < 64; ++k) {
    const double az = -0.6 + 1.2 * k / 63.0;
    const Eigen::Vector3d dir(std::cos(az), std::sin(az), -0.05);
    const Eigen::Vector3d o(-0.5, 0.1, 0.6);
    const auto hit = s.ray_cast(o, dir.normalized(), 20.0);
    ASSERT_TRUE(hit);
    const Eigen::Vector3d p = o + *hit * dir.normalized();
    const double d = p.z() <= 1e-9 ? 0.0 : s.obstacle_distance(p);
    EXPECT_NEAR(d, 0.0, 1e-6) << "az " << az;
  }
}

// ------------------------------------------------------------------------------ surface / bounds

TEST(ScenarioSurface, PointsLieOnSurfacesAndCoverThem) {
  Scenario s = one_box();
  s.cylinders = one_cylinder().cylinders;
  const auto pts = s.surface_points(0.1);
  ASSERT_GT(pts.size(), 500u);
  for (const auto& p : pts) {
    EXPECT_NEAR(s.obstacle_distance(p.cast<double>()), 0.0, 1e-5);
  }
  // A probe on the box face has a surface point within about the spacing.
  const Eigen::Vector3f probe(1.0f, 0.33f, 0.47f);
  double nearest = 1e9;
  for (const auto& p : pts) nearest = std::min(nearest, static_cast<double>((p - probe).norm()));
  EXPECT_LT(nearest, 0.1);
  EXPECT_THROW(s.surface_points(0.0), std::invalid_argument);
}

TEST(ScenarioBounds, InclusiveBox) {
  Scenario s;
  EXPECT_TRUE(s.inside_bounds({10.0, -10.0, 0.0}));
  EXPECT_FALSE(s.inside_bounds({10.01, 0.0, 1.0}));
  EXPECT_FALSE(s.inside_bounds({0.0, 0.0, -0.01}));
}

// ------------------------------------------------------------------------------ parsing

TEST(ScenarioParse, MinimalAndBothBoxForms) {
  const Scenario s = parse_scenario(std::string(kMinimal) + R"(
description: d
goals_m: [[0.5, 2, 0], [3, 4, 0]]
boxes:
  - {min_m: [1, 1, 0], max_m: [2, 2, 1]}
  - {center_m: [-2, -2, 0.5], size_m: [1, 2, 1]}
cylinders:
  - {center_xy_m: [3, -3], radius_m: 0.25, z_max_m: 2}
)",
                                    "inline");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.description, "d");
  EXPECT_DOUBLE_EQ(s.start.yaw_rad, 0.5);
  ASSERT_EQ(s.goals_m.size(), 2u);
  EXPECT_DOUBLE_EQ(s.goals_m[1].y(), 4.0);
  ASSERT_EQ(s.boxes.size(), 2u);
  EXPECT_TRUE(s.boxes[1].min_corner_m.isApprox(Eigen::Vector3d(-2.5, -3.0, 0.0)));
  EXPECT_TRUE(s.boxes[1].max_corner_m.isApprox(Eigen::Vector3d(-1.5, -1.0, 1.0)));
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(s.cylinders[0].z_min_m, 0.0);
  EXPECT_DOUBLE_EQ(s.cylinders[0].z_max_m, 2.0);
}

TEST(ScenarioParse, UnknownKeysNameFileAndKey) {
  std::string msg = expect_parse_error(std::string(kMinimal) + "colour: red\n");
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'colour'"), std::string::npos) << msg;

  msg = expect_parse_error(std::string(kMinimal) +
                           "boxes:\n  - {min_m: [1,1,0], max_m: [2,2,1]}\n"
                           "  - {min_m: [1,1,0], max_m: [2,2,1], heigth: 2}\n");
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("boxes[1].heigth"), std::string::npos) << msg;

  msg = expect_parse_error(R"(
name: t
bounds: {min_m: [-5, -5, 0], max_m: [5, 5, 3], ceiling: 4}
start: {position_m: [0, 0, 0], yaw_rad: 0}
)");
  EXPECT_NE(msg.find("bounds.ceiling"), std::string::npos) << msg;

  msg = expect_parse_error("name: t\ngenerator: random_field\nrandom_field: {sed: 3}\n");
  EXPECT_NE(msg.find("random_field.sed"), std::string::npos) << msg;
}

TEST(ScenarioParse, BadValuesNameTheKey) {
  struct BadValue {
    std::string yaml;
    std::vector<std::string> named;  ///< what the error must mention
  };
  const std::string minimal(kMinimal);
  const BadValue kBadValues[] = {
      {minimal + "cylinders:\n  - {center_xy_m: [1, 1], radius_m: -1, z_max_m: 1}\n",
       {"cylinders[0].radius_m"}},
      {minimal + "goals_m: [[1, 2]]\n", {"goals_m[0]"}},
      {minimal + "goals_m: [[1, abc, 0]]\n", {"goals_m[0][1]"}},
      {"name: t\nbounds: {min_m: [0,0,0], max_m: [1,1,1]}\n", {"start"}},
      {minimal + "boxes: [{min_m: [4, 4, 0], max_m: [6, 6, 1]}]\n", {"boxes[0]", "bounds"}},
      {minimal + "goals_m: [[9, 0, 0]]\n", {"goals_m[0]"}},
      {minimal + "boxes: [{min_m: [-1,-1,0], max_m: [1,1,1]}]\n", {"start.position_m"}},
      {"name: [unclosed\n", {"test.yaml"}},
      {minimal + "generator: maze\n", {"generator"}},
  };
  for (const BadValue& bad : kBadValues) {
    const std::string msg = expect_parse_error(bad.yaml);
    for (const std::string& part : bad.named) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(ScenarioParse, MissingFileNamesThePath) {
  try {
    load_scenario("/nonexistent/scene.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.yaml"), std::string::npos);
  }
}

// ------------------------------------------------------------------------------ random field

TEST(RandomField, DeterministicFromSeedAndKeepsClear) {
  RandomFieldOptions o;
  o.seed = 7;
  const Scenario a = generate_random_field(o);
  const Scenario b = generate_random_field(o);
  o.seed = 8;
  const Scenario c = generate_random_field(o);
  ASSERT_EQ(a.boxes.size(), 25u);
  ASSERT_EQ(a.cylinders.size(), 15u);
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].min_corner_m, b.boxes[i].min_corner_m);
    EXPECT_EQ(a.boxes[i].max_corner_m, b.boxes[i].max_corner_m);
  }
  bool differs = false;
  for (size_t i = 0; i < a.boxes.size() && i < c.boxes.size(); ++i) {
    differs = differs || a.boxes[i].min_corner_m != c.boxes[i].min_corner_m;
  }
  EXPECT_TRUE(differs);
  ASSERT_EQ(a.goals_m.size(), 1u);
  for (const Eigen::Vector3d& p : {a.start.position_m, a.goals_m.front()}) {
    for (double z : {0.1, 0.4}) {
      EXPECT_GT(a.obstacle_distance(Eigen::Vector3d(p.x(), p.y(), z)),
                o.keep_clear_radius_m - 1e-9);
    }
  }
  for (const auto& box : a.boxes) {
    EXPECT_DOUBLE_EQ(box.max_corner_m.z(), o.low_height_m);
    EXPECT_TRUE(a.inside_bounds(box.min_corner_m) && a.inside_bounds(box.max_corner_m));
  }
  for (const auto& cyl : a.cylinders) EXPECT_DOUBLE_EQ(cyl.z_max_m, o.tall_height_m);
  EXPECT_GE(a.bounds_max_m.z(), o.tall_height_m);
}

TEST(RandomField, RejectsBadOptions) {
  RandomFieldOptions o;
  o.size_xy_m = 1.0;
  EXPECT_THROW(generate_random_field(o), std::invalid_argument);
  o = RandomFieldOptions{};
  o.low_obstacle_count = -1;
  EXPECT_THROW(generate_random_field(o), std::invalid_argument);
}

// ------------------------------------------------------------------------------ shipped scenes

/// Ground reachability on a 5 cm grid for a robot of the given radius (crawling only).
bool ground_reachable(const Scenario& s, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                      double robot_radius_m) {
  constexpr double kCell = 0.05;
  constexpr double kProbeZ = 0.1;
  const int nx = static_cast<int>((s.bounds_max_m.x() - s.bounds_min_m.x()) / kCell) + 1;
  const int ny = static_cast<int>((s.bounds_max_m.y() - s.bounds_min_m.y()) / kCell) + 1;
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    return std::make_pair(static_cast<int>(std::lround((p.x() - s.bounds_min_m.x()) / kCell)),
                          static_cast<int>(std::lround((p.y() - s.bounds_min_m.y()) / kCell)));
  };
  const auto free = [&](int i, int j) {
    const Eigen::Vector3d p(s.bounds_min_m.x() + i * kCell, s.bounds_min_m.y() + j * kCell,
                            kProbeZ);
    return s.obstacle_distance(p) > robot_radius_m;
  };
  std::vector<char> seen(static_cast<size_t>(nx * ny), 0);
  std::queue<std::pair<int, int>> open;
  const auto start = cell_of(from);
  const auto goal = cell_of(to);
  open.push(start);
  seen[start.first * ny + start.second] = 1;
  while (!open.empty()) {
    const auto [i, j] = open.front();
    open.pop();
    if (i == goal.first && j == goal.second) return true;
    const int di[] = {1, -1, 0, 0};
    const int dj[] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k];
      const int b = j + dj[k];
      if (a < 0 || b < 0 || a >= nx || b >= ny || seen[a * ny + b]) continue;
      seen[a * ny + b] = 1;
      if (free(a, b)) open.push({a, b});
    }
  }
  return false;
}

constexpr double kRobotRadius_m = 0.25;

TEST(ShippedScenes, Scene1BlockCrawlableWallNot) {
  const Scenario s = load_scenario(scenario_dir() + "scene1_block_wall.yaml");
  ASSERT_EQ(s.goals_m.size(), 1u);
  ASSERT_EQ(s.boxes.size(), 2u);
  const BoxObstacle& wall = s.boxes[1];
  EXPECT_DOUBLE_EQ(wall.min_corner_m.y(), s.bounds_min_m.y());
  EXPECT_DOUBLE_EQ(wall.max_corner_m.y(), s.bounds_max_m.y());
  EXPECT_GE(wall.max_corner_m.z(), 1.0);
  EXPECT_LE(wall.max_corner_m.z(), 1.5);
  EXPECT_GE(s.bounds_max_m.z() - wall.max_corner_m.z(), 1.0);  // room to fly over
  // In front of the wall, past the block: reachable by crawling. Behind the wall: not.
  const Eigen::Vector3d before_wall(5.0, 0.0, 0.0);
  EXPECT_TRUE(ground_reachable(s, s.start.position_m, before_wall, kRobotRadius_m));
  EXPECT_FALSE(ground_reachable(s, s.start.position_m, s.goals_m[0], kRobotRadius_m));
  // The block is in the way of the straight line.
  EXPECT_TRUE(s.ray_cast({0.0, 0.0, 0.2}, {1.0, 0.0, 0.0}, 5.0).has_value());
}

TEST(ShippedScenes, Scene2ChannelsNeedOneFlight) {
  const Scenario s = load_scenario(scenario_dir() + "scene2_channels.yaml");
  ASSERT_EQ(s.goals_m.size(), 3u);
  EXPECT_GT(s.boxes.size(), 8u);
  EXPECT_TRUE(ground_reachable(s, s.start.position_m, s.goals_m[0], kRobotRadius_m));
  EXPECT_FALSE(ground_reachable(s, s.goals_m[0], s.goals_m[1], kRobotRadius_m));
  EXPECT_TRUE(ground_reachable(s, s.goals_m[1], s.goals_m[2], kRobotRadius_m));
}

TEST(ShippedScenes, OpenFloorAndRandomFieldLoad) {
  const Scenario open = load_scenario(scenario_dir() + "open_floor.yaml");
  EXPECT_TRUE(open.boxes.empty() && open.cylinders.empty());
  ASSERT_EQ(open.goals_m.size(), 1u);
  EXPECT_GT(open.goals_m[0].y(), 1.0);  // lateral goal
  const Scenario field = load_scenario(scenario_dir() + "random_field.yaml");
  EXPECT_EQ(field.name, "random_field");
  RandomFieldOptions o;
  o.seed = 42;
  const Scenario direct = generate_random_field(o);
  ASSERT_EQ(field.boxes.size(), direct.boxes.size());
  ASSERT_EQ(field.cylinders.size(), direct.cylinders.size());
  EXPECT_EQ(field.boxes[3].min_corner_m, direct.boxes[3].min_corner_m);
}

}  // namespace
}  // namespace hyfcq

namespace hyfcq {
namespace {
TEST(ScenarioSolidPoints, FillTheVolumeOfBoxesAndCylinders) {
  const Scenario s = parse_scenario(R"(
name: t
bounds: {min_m: [-5, -5, 0], max_m: [5, 5, 3]}
start: {position_m: [-4, -4, 0], yaw_rad: 0}
boxes: [{min_m: [0, 0, 0], max_m: [1, 1, 1]}]
cylinders: [{center_xy_m: [3, 3], radius_m: 0.5, z_max_m: 1}]
)", "inline");
  const auto surface = s.surface_points(0.1);
  const auto solid = s.solid_points(0.1);
  EXPECT_GT(solid.size(), surface.size() + 900);  // >= 10 x 10 x 10 interior points of the box
  bool centre_of_box = false, centre_of_cylinder = false;
  for (const auto& p : solid) {
    EXPECT_LE(s.obstacle_distance(p.cast<double>()), 1e-6);  // every point is in or on an obstacle
    centre_of_box = centre_of_box || (p.cast<double>() - Eigen::Vector3d(0.55, 0.55, 0.55)).norm() < 0.06;
    centre_of_cylinder = centre_of_cylinder || (p.head<2>().cast<double>() - Eigen::Vector2d(3.05, 3.05)).norm() < 0.06;
  }
  EXPECT_TRUE(centre_of_box);
  EXPECT_TRUE(centre_of_cylinder);
}
}  // namespace
}  // namespace hyfcq
