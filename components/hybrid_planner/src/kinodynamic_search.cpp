#include "hyfcq/hybrid_planner/kinodynamic_search.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::hybrid_planner {
namespace {

constexpr double kMinChordM = 0.02;          ///< crawl check: chords shorter than this merge
constexpr double kCrawlToleranceRad = 1e-3;  ///< numerical slack of the crawl check
constexpr double kGroundToleranceM = 1e-6;   ///< "not below ground"
constexpr double kHeadingFromVelocityMps = 0.05;
constexpr double kYawFromDisplacementM = 1e-6;
constexpr std::array<double, 3> kShotDurationScales{1.0, 1.5, 2.0};
constexpr int kWallClockCheckPeriod = 32;
constexpr int kVoxelBits = 18;
constexpr int64_t kVoxelLimit = int64_t{1} << kVoxelBits;

/// A search node (Alg. 1): primitive (input, duration) that ends here, end voxel key, state,
/// yaw (eq. 16D), crawl tangent, costs and parent.
struct Node {
  Eigen::Vector3d position_m;
  Eigen::Vector3d velocity_mps;
  Eigen::Vector3d input_mps2;  ///< world frame
  double duration_s{0.0};
  double yaw_rad{0.0};         ///< psi_t0 of the children (eq. 16D)
  std::optional<double> heading_rad;  ///< crawl tangent at the end of the primitive
  double g_c{0.0};
  double g_air{0.0};
  double f_c{0.0};
  int32_t parent{-1};
  uint64_t key{0};
  bool airborne{false};
  bool closed{false};
};

/// Open-set entry; stale entries (node since improved or closed) are skipped on pop.
struct OpenEntry {
  double f_c;
  uint64_t sequence;
  int32_t node;
  bool operator>(const OpenEntry& o) const {
    return f_c > o.f_c || (f_c == o.f_c && sequence > o.sequence);
  }
};

/// Ground connectivity of the goal (heuristic term, SearchConfig::ground_connectivity_weight): a
/// 2D grid over the map, flooded best-first from the goal's cell towards the start's cell through
/// cells a ground node could occupy. If the flood reaches the start the term is off. Otherwise a
/// ground node outside the goal's component must take off with a primitive (a shot may not take
/// off towards a ground goal), so it pays at least transition_cost + air_cost more than the
/// distance-based heuristic sees; the search scales that by a ramp on the chamfer distance to the
/// component. The free test is permissive (half-diagonal slack), so a passage a primitive could
/// use is never closed. Maps over kMaxCells cells leave the term off.
class GroundComponent {
 public:
  static constexpr double kCellM = 0.2;
  static constexpr size_t kMaxCells = size_t{1} << 18;

  GroundComponent(const EnvironmentQuery& env, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& goal, double blocked_below_m, double z_threshold_m) {
    const Eigen::Vector3d lo = env.bounds_min_m();
    const Eigen::Vector3d hi = env.bounds_max_m();
    origin_ = lo.head<2>();
    nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / kCellM)));
    ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / kCellM)));
    if (static_cast<size_t>(nx_) * static_cast<size_t>(ny_) > kMaxCells) return;
    const double free_above_m = blocked_below_m - 0.5 * std::sqrt(2.0) * kCellM;
    const double z_low = std::max(0.0, lo.z());
    const double z_mid = std::max(z_low, 0.5 * z_threshold_m);
    // 0 unknown, 1 free (reached), 2 blocked.
    state_.assign(static_cast<size_t>(nx_) * ny_, 0);
    const int start_cell = cell_of(start);
    const int goal_cell = cell_of(goal);
    const int sx = start_cell / ny_;
    const int sy = start_cell % ny_;
    auto priority = [&](int cell) {
      const int dx = cell / ny_ - sx;
      const int dy = cell % ny_ - sy;
      return dx * dx + dy * dy;
    };
    auto is_free = [&](int cell) {
      if (cell == start_cell || cell == goal_cell) return true;
      const double x = origin_.x() + (cell / ny_ + 0.5) * kCellM;
      const double y = origin_.y() + (cell % ny_ + 0.5) * kCellM;
      const Eigen::Vector3d a(x, y, z_low);
      if (env.distance_m(a) >= free_above_m) return true;
      return env.distance_m(Eigen::Vector3d(x, y, z_mid)) >= free_above_m;
    };
    std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>,
                        std::greater<std::pair<int, int>>> open;
    state_[goal_cell] = 1;
    open.push({priority(goal_cell), goal_cell});
    while (!open.empty()) {
      const int cell = open.top().second;
      open.pop();
      if (cell == start_cell) return;  // connected: the term stays off
      const int cx = cell / ny_;
      const int cy = cell % ny_;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          const int x = cx + dx;
          const int y = cy + dy;
          if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
          const int next = x * ny_ + y;
          if (state_[next] != 0) continue;
          state_[next] = is_free(next) ? 1 : 2;
          if (state_[next] == 1) open.push({priority(next), next});
        }
      }
    }
    active_ = true;  // exhausted without reaching the start: state_ == 1 is the goal component
    // Chamfer distance (two passes, 8 neighbours) of every cell to the goal component.
    constexpr float kFar = 1e9f;
    const float straight = static_cast<float>(kCellM);
    const float diagonal = static_cast<float>(std::sqrt(2.0) * kCellM);
    distance_.assign(state_.size(), kFar);
    for (size_t i = 0; i < state_.size(); ++i) {
      if (state_[i] == 1) distance_[i] = 0.0f;
    }
    auto relax = [&](int x, int y, int dx, int dy, float step) {
      const int nx = x + dx;
      const int ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= nx_ || ny >= ny_) return;
      float& d = distance_[static_cast<size_t>(x) * ny_ + y];
      d = std::min(d, distance_[static_cast<size_t>(nx) * ny_ + ny] + step);
    };
    for (int x = 0; x < nx_; ++x) {
      for (int y = 0; y < ny_; ++y) {
        relax(x, y, -1, 0, straight);
        relax(x, y, 0, -1, straight);
        relax(x, y, -1, -1, diagonal);
        relax(x, y, -1, 1, diagonal);
      }
    }
    for (int x = nx_ - 1; x >= 0; --x) {
      for (int y = ny_ - 1; y >= 0; --y) {
        relax(x, y, 1, 0, straight);
        relax(x, y, 0, 1, straight);
        relax(x, y, 1, 1, diagonal);
        relax(x, y, 1, -1, diagonal);
      }
    }
  }

  bool active() const { return active_; }
  /// 0 for a ground node at p inside the goal's ground component; else the distance [m] (through
  /// anything, as the robot flies) to that component.
  double cut_off_distance_m(const Eigen::Vector3d& p) const {
    return active_ ? static_cast<double>(distance_[cell_of(p)]) : 0.0;
  }

 private:
  int cell_of(const Eigen::Vector3d& p) const {
    const int x = std::clamp(static_cast<int>(std::floor((p.x() - origin_.x()) / kCellM)), 0, nx_ - 1);
    const int y = std::clamp(static_cast<int>(std::floor((p.y() - origin_.y()) / kCellM)), 0, ny_ - 1);
    return x * ny_ + y;
  }

  Eigen::Vector2d origin_{Eigen::Vector2d::Zero()};
  int nx_{1};
  int ny_{1};
  std::vector<uint8_t> state_;
  std::vector<float> distance_;
  bool active_{false};
};

double tan_penalty(const SearchConfig& c, const Node& n) {
  if (!n.airborne) return 0.0;
  return c.tan_flying_cost * n.position_m.z() / c.tan_barrier_max_m + c.tan_flying_cost_base;
}

}  // namespace

const char* to_string(SearchStatus status) {
  static constexpr std::array kNames{"solved", "no_path", "start_invalid", "goal_invalid",
                                     "timeout"};
  return enum_name<SearchStatus::kTimeout>(status, kNames, "unknown");
}

double SearchPath::duration_s() const {
  double t = 0.0;
  for (const auto& prim : primitives) t += prim.duration_s;
  if (shot) t += shot->duration_s;
  return t;
}

void SearchPath::state_at(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v,
                          Eigen::Vector3d* a) const {
  double t = std::clamp(t_s, 0.0, duration_s());
  for (size_t i = 0; i < primitives.size(); ++i) {
    const auto& prim = primitives[i];
    const bool last = (i + 1 == primitives.size()) && !shot;
    if (t <= prim.duration_s || last) {
      t = std::min(t, prim.duration_s);
      if (p) *p = prim.start_position_m + prim.start_velocity_mps * t + 0.5 * prim.input_mps2 * t * t;
      if (v) *v = prim.start_velocity_mps + prim.input_mps2 * t;
      if (a) *a = prim.input_mps2;
      return;
    }
    t -= prim.duration_s;
  }
  if (shot) {
    t = std::min(t, shot->duration_s);
    if (p) *p = shot->position(t);
    if (v) *v = shot->velocity(t);
    if (a) *a = shot->acceleration(t);
    return;
  }
  if (p) p->setConstant(std::nan(""));
  if (v) v->setZero();
  if (a) a->setZero();
}

bool crawl_limit_ok(const std::vector<Eigen::Vector3d>& samples, double z_threshold_m,
                    double r_min_m, std::optional<double>& heading_rad) {
  if (samples.empty()) return true;
  Eigen::Vector3d anchor = samples.front();
  double previous_chord_m = 0.0;  // 0: heading is a tangent, not a chord
  for (size_t k = 1; k < samples.size(); ++k) {
    const Eigen::Vector3d& q = samples[k];
    if (q.z() >= z_threshold_m || anchor.z() >= z_threshold_m) {
      anchor = q;
      heading_rad.reset();
      previous_chord_m = 0.0;
      continue;
    }
    const Eigen::Vector2d chord = (q - anchor).head<2>();
    const double d = chord.norm();
    if (d < kMinChordM) continue;
    const double theta = std::atan2(chord.y(), chord.x());
    if (heading_rad) {
      const double reach = previous_chord_m > 0.0 ? 0.5 * (previous_chord_m + d) : d;
      if (std::abs(angle_diff(theta, *heading_rad)) > reach / r_min_m + kCrawlToleranceRad) {
        return false;
      }
    }
    heading_rad = theta;
    previous_chord_m = d;
    anchor = q;
  }
  return true;
}

KinodynamicHybridSearch::KinodynamicHybridSearch(const SearchConfig& config) : config_(config) {
  const auto& c = config_;
  if (c.input_resolution < 1) throw std::invalid_argument("SearchConfig: input_resolution < 1");
  if (c.min_forward_input_steps < 0 || c.min_forward_input_steps > c.input_resolution) {
    throw std::invalid_argument("SearchConfig: min_forward_input_steps (alpha) not in [0, r]");
  }
  if (!(c.max_velocity_mps > 0.0) || !(c.max_acceleration_mps2 > 0.0) ||
      !(c.primitive_duration_s > 0.0) || !(c.resolution_m > 0.0) ||
      !(c.min_turning_radius_m > 0.0) || !(c.collision_step_m > 0.0) || c.yaw_bin_count < 1 ||
      !(c.time_weight > 0.0) || !(c.heuristic_weight >= 0.0) || !(c.ground_connectivity_weight >= 0.0) || !(c.cut_off_full_m >= 0.0) || !(c.cut_off_ramp_m > 0.0) || !(c.air_cost >= 0.0) || !(c.transition_cost >= 0.0) ||
      c.max_expansions < 1 || !(c.min_time_speed_fraction > 0.0) ||
      !(c.tan_barrier_max_m > 0.0) || !(c.clearance_margin_m >= 0.0) || !(c.velocity_margin_mps >= 0.0)) {
    throw std::invalid_argument("SearchConfig: a limit, weight, step or budget is not positive");
  }
  const int r = c.input_resolution;
  const double u_max = c.max_acceleration_mps2;
  const double norm_limit = u_max * (1.0 + 1e-9);
  for (int ix = -r; ix <= r; ++ix) {
    for (int iy = -r; iy <= r; ++iy) {
      for (int iz = -r; iz <= r; ++iz) {
        const Eigen::Vector3d u = Eigen::Vector3d(ix, iy, iz) * (u_max / r);
        if (u.norm() > norm_limit) continue;
        aerial_inputs_.push_back(u);
        const bool literal_ok = ix >= c.min_forward_input_steps;
        if (c.variant == PlannerVariant::kTabv || !c.literal_forward_inputs || literal_ok) {
          terrestrial_inputs_.push_back(u);
        }
      }
    }
  }
}

/// One search() call: the query, the node pool with the open set P and the closed set C, and
/// the steps of Alg. 1 as methods (search() below is the algorithm's loop).
class KinodynamicHybridSearch::Run {
 public:
  Run(const KinodynamicHybridSearch& owner, const StartState& start, const Eigen::Vector3d& goal,
      const EnvironmentQuery& env)
      : c_(owner.config_),
        aerial_inputs_(owner.aerial_inputs_),
        terrestrial_inputs_(owner.terrestrial_inputs_),
        start_(start),
        goal_(goal),
        env_(env),
        wall_start_(std::chrono::steady_clock::now()) {}

  /// Initialize(): validates the query, prepares the heuristic and puts the start node into P.
  /// False if the query is invalid (result() says why).
  bool initialize();
  /// n_c <- P.pop(), C.insert(n_c), skipping stale entries; sets current(). False when P is
  /// empty or a budget is exhausted (result() says which).
  bool pop();
  /// ReachGoal(n_c).
  bool reach_goal() const { return (current_.position_m - goal_).norm() <= c_.goal_tolerance_m; }
  /// AnalyticExpand(n_c): the minimum-effort shot to (goal, v = 0), checked like a primitive.
  bool analytic_expand() { return analytic_expand(current_, current_index_ == 0); }
  /// AerialExpand(n_c) or TerrestrialExpand(n_c): children states, costs and keys.
  void expand();
  /// Prune(): one child per key, the least f_c (ties by input order).
  void prune();
  /// The loop over the pruned children: C.contain, CheckFeasible, then P.add or a better g_c.
  void add_feasible_children();
  /// RetrievePath() from n_c.
  SearchResult retrieve_path();
  SearchResult result() const { return result_; }

 private:
  bool fail(SearchStatus status, std::string reason) {
    result_.status = status;
    result_.reason = std::move(reason);
    return false;
  }
  bool validate_query();
  bool key_of(const Eigen::Vector3d& p, bool airborne, double yaw, uint64_t* key) const;
  double heuristic(const Node& n) const;
  bool blocked(const Eigen::Vector3d& q) const {
    if (c_.clearance_margin_m > 0.0) return !env_.inside(q) || env_.distance_m(q) < blocked_below_m_;
    return env_.is_occupied(q);
  }
  /// CheckFeasible(): limits, ground, collision (ends first), crawl limit on ground parts.
  bool check_feasible(const Node& parent, Node& child);
  bool analytic_expand(const Node& n, bool is_root);
  /// The shot's samples may change mode at most once, ground -> air only towards an airborne goal.
  bool shot_mode_changes_ok(const Node& n) const;
  bool shot_collision_free() const;

  const SearchConfig& c_;
  const std::vector<Eigen::Vector3d>& aerial_inputs_;
  const std::vector<Eigen::Vector3d>& terrestrial_inputs_;
  const StartState& start_;
  const Eigen::Vector3d& goal_;
  const EnvironmentQuery& env_;
  const std::chrono::steady_clock::time_point wall_start_;
  SearchResult result_;

  // Set by initialize().
  bool hyfcq_{false};
  bool goal_airborne_{false};
  double tau_{0.0};
  double v_limit_{0.0};
  double min_speed_{0.0};
  Eigen::Vector3d origin_{Eigen::Vector3d::Zero()};
  const Eigen::Vector3d zero_{Eigen::Vector3d::Zero()};
  double blocked_below_m_{0.0};
  double cut_off_cost_{0.0};
  std::optional<GroundComponent> ground_component_;
  bool use_cut_off_{false};

  std::vector<Node> nodes_;
  std::unordered_map<uint64_t, int32_t> table_;  // P and C: one node per key
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<OpenEntry>> open_;
  uint64_t sequence_{0};

  Node current_;  // copy of n_c: nodes_ may reallocate while its children are added
  int32_t current_index_{-1};
  std::vector<Eigen::Vector3d> samples_;  // of the primitive or shot being checked
  std::optional<CubicShot> found_shot_;
  std::vector<Node> candidates_;  // generated children of n_c, in input order
  std::vector<int32_t> order_;
  std::vector<int32_t> survivors_;
  /// Why children were dropped, for the reason of a search that finds no path.
  struct Rejections {
    int alpha{0};        ///< forward displacement below the alpha minimum (eq. 16)
    int limits{0};       ///< over v_max or below the ground
    int outside{0};      ///< outside the search grid, or the parent's voxel
    int collision{0};    ///< a sample blocked (inflated obstacle, clearance margin, map bounds)
    int crawl_limit{0};  ///< ground part tighter than R_min
    int visited{0};      ///< key already closed
  } rejected_;
};

SearchResult KinodynamicHybridSearch::search(const StartState& start, const Eigen::Vector3d& goal,
                                             const EnvironmentQuery& env) const {
  Run run(*this, start, goal, env);
  if (!run.initialize()) return run.result();
  while (run.pop()) {
    if (run.reach_goal() || run.analytic_expand()) return run.retrieve_path();
    run.expand();
    run.prune();
    run.add_feasible_children();
  }
  return run.result();
}

bool KinodynamicHybridSearch::Run::validate_query() {
  const StartState& start = start_;
  const Eigen::Vector3d& goal = goal_;
  const EnvironmentQuery& env = env_;
  if (!start.position_m.allFinite() || !start.velocity_mps.allFinite() ||
      !start.acceleration_mps2.allFinite() || !std::isfinite(start.yaw_rad)) {
    return fail(SearchStatus::kStartInvalid, "start state is not finite");
  }
  if (!goal.allFinite()) return fail(SearchStatus::kGoalInvalid, "goal is not finite");
  if (!env.inside(start.position_m)) return fail(SearchStatus::kStartInvalid, "start outside the map");
  if (start.position_m.z() < -kGroundToleranceM) {
    return fail(SearchStatus::kStartInvalid, "start below the ground");
  }
  if (env.is_occupied(start.position_m)) {
    return fail(SearchStatus::kStartInvalid, "start in an (inflated) obstacle");
  }
  if (!env.inside(goal)) return fail(SearchStatus::kGoalInvalid, "goal outside the map");
  if (goal.z() < -kGroundToleranceM) return fail(SearchStatus::kGoalInvalid, "goal below the ground");
  if (env.is_occupied(goal)) return fail(SearchStatus::kGoalInvalid, "goal in an (inflated) obstacle");
  return true;
}

bool KinodynamicHybridSearch::Run::initialize() {
  if (!validate_query()) return false;
  const auto& c = c_;
  hyfcq_ = c.variant == PlannerVariant::kHyfcq;
  goal_airborne_ = goal_.z() >= c.z_threshold_m;
  tau_ = c.primitive_duration_s;
  v_limit_ = c.max_velocity_mps + c.velocity_margin_mps;
  min_speed_ = c.min_time_speed_fraction * c.max_velocity_mps;
  origin_ = env_.bounds_min_m();
  blocked_below_m_ = env_.inflation_m() + c.clearance_margin_m;
  // Heuristic extension: ground nodes cut off from a ground goal must take off (see above).
  cut_off_cost_ = hyfcq_ ? c.ground_connectivity_weight * (c.transition_cost + c.air_cost) : 0.0;
  if (hyfcq_ && !goal_airborne_ && cut_off_cost_ > 0.0) {
    ground_component_.emplace(env_, start_.position_m, goal_, blocked_below_m_, c.z_threshold_m);
  }
  use_cut_off_ = ground_component_ && ground_component_->active();

  nodes_.reserve(4096);
  Node root;
  root.position_m = start_.position_m;
  root.velocity_mps = start_.velocity_mps;
  root.input_mps2 = start_.acceleration_mps2;
  root.yaw_rad = wrap_angle(start_.yaw_rad);
  root.airborne = root.position_m.z() >= c.z_threshold_m;
  if (!root.airborne) {
    const Eigen::Vector2d vxy = start_.velocity_mps.head<2>();
    root.heading_rad = vxy.norm() >= 2.0 * kHeadingFromVelocityMps
                           ? std::atan2(vxy.y(), vxy.x())
                           : root.yaw_rad;
  }
  if (!key_of(root.position_m, root.airborne, root.yaw_rad, &root.key)) {
    return fail(SearchStatus::kStartInvalid, "start outside the search grid");
  }
  root.f_c = heuristic(root);
  nodes_.push_back(root);
  table_.emplace(root.key, 0);
  open_.push({root.f_c, sequence_++, 0});
  result_.nodes_generated = 1;
  return true;
}

bool KinodynamicHybridSearch::Run::key_of(const Eigen::Vector3d& p, bool airborne, double yaw,
                                          uint64_t* key) const {
  const auto& c = c_;
  const Eigen::Vector3d idx = ((p - origin_) / c.resolution_m).array().floor();
  if ((idx.array() < 0.0).any() || (idx.array() >= static_cast<double>(kVoxelLimit)).any()) {
    return false;
  }
  uint64_t yaw_bin = 0;
  if (!airborne && c.yaw_bin_count > 1) {
    const double frac = (wrap_angle(yaw) + kPi) / (2.0 * kPi);
    yaw_bin = static_cast<uint64_t>(std::floor(frac * c.yaw_bin_count)) %
              static_cast<uint64_t>(c.yaw_bin_count);
  }
  *key = static_cast<uint64_t>(idx.x()) | (static_cast<uint64_t>(idx.y()) << kVoxelBits) |
         (static_cast<uint64_t>(idx.z()) << (2 * kVoxelBits)) |
         (static_cast<uint64_t>(airborne) << (3 * kVoxelBits)) |
         (yaw_bin << (3 * kVoxelBits + 1));
  return true;
}

double KinodynamicHybridSearch::Run::heuristic(const Node& n) const {
  const auto& c = c_;
  const double t_min = (goal_ - n.position_m).norm() / min_speed_;
  double h = c.heuristic_weight *
             obvp_min_cost(n.position_m, n.velocity_mps, goal_, zero_, c.time_weight, t_min, nullptr);
  if (use_cut_off_ && !n.airborne) {
    const double d = ground_component_->cut_off_distance_m(n.position_m);
    if (d > 0.0) {
      h += cut_off_cost_ *
           std::clamp((c.cut_off_full_m + c.cut_off_ramp_m - d) / c.cut_off_ramp_m, 0.0, 1.0);
    }
  }
  return h;
}

bool KinodynamicHybridSearch::Run::pop() {
  const auto& c = c_;
  while (!open_.empty()) {
    const OpenEntry entry = open_.top();
    open_.pop();
    Node& current_ref = nodes_[entry.node];
    if (current_ref.closed || entry.f_c != current_ref.f_c) continue;  // stale
    if (result_.expansions >= c.max_expansions) {
      return fail(SearchStatus::kTimeout,
                  "expansion budget of " + std::to_string(c.max_expansions) + " exhausted");
    }
    current_ref.closed = true;  // C.insert(n_c)
    ++result_.expansions;
    if (c.max_wall_time_s > 0.0 && result_.expansions % kWallClockCheckPeriod == 0) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
      if (elapsed > c.max_wall_time_s) return fail(SearchStatus::kTimeout, "wall-time budget exhausted");
    }
    current_index_ = entry.node;
    current_ = current_ref;
    return true;
  }
  const Rejections& r = rejected_;
  return fail(SearchStatus::kNoPath,
              "open set exhausted after " + std::to_string(result_.expansions) +
                  " expansions (children dropped: " + std::to_string(r.collision) + " blocked, " +
                  std::to_string(r.crawl_limit) + " crawl limit, " + std::to_string(r.alpha) +
                  " alpha, " + std::to_string(r.limits) + " v_max/ground, " +
                  std::to_string(r.outside) + " outside grid, " + std::to_string(r.visited) +
                  " visited)");
}

bool KinodynamicHybridSearch::Run::check_feasible(const Node& parent, Node& child) {
  const auto& c = c_;
  if (child.velocity_mps.norm() > v_limit_ || child.position_m.z() < -kGroundToleranceM) {
    ++rejected_.limits;
    return false;
  }
  if (blocked(child.position_m)) {
    ++rejected_.collision;
    return false;
  }
  const double length_bound = parent.velocity_mps.norm() * child.duration_s +
                              0.5 * child.input_mps2.norm() * child.duration_s * child.duration_s;
  const int n = std::max(2, static_cast<int>(std::ceil(length_bound / c.collision_step_m)));
  samples_.clear();
  samples_.push_back(parent.position_m);
  for (int k = 1; k < n; ++k) {
    const double t = child.duration_s * k / n;
    const Eigen::Vector3d q =
        parent.position_m + parent.velocity_mps * t + 0.5 * child.input_mps2 * t * t;
    if (q.z() < -kGroundToleranceM || blocked(q)) {
      ++(q.z() < -kGroundToleranceM ? rejected_.limits : rejected_.collision);
      return false;
    }
    samples_.push_back(q);
  }
  samples_.push_back(child.position_m);
  if (hyfcq_ && !(parent.airborne && child.airborne)) {
    std::optional<double> heading = parent.airborne ? std::nullopt : parent.heading_rad;
    if (c.crawl_limit_check && !crawl_limit_ok(samples_, c.z_threshold_m, c.min_turning_radius_m, heading)) {
      ++rejected_.crawl_limit;
      return false;
    }
    const Eigen::Vector2d vxy = child.velocity_mps.head<2>();
    if (!child.airborne && vxy.norm() >= kHeadingFromVelocityMps) {
      child.heading_rad = std::atan2(vxy.y(), vxy.x());
    } else {
      child.heading_rad = child.airborne ? std::nullopt : heading;
    }
  }
  return true;
}

bool KinodynamicHybridSearch::Run::shot_mode_changes_ok(const Node& n) const {
  // The shot pays no g_air, so it may not take off on its own (a "hop" over the crawl
  // limit): at most one mode change, and ground -> air only towards an airborne goal.
  bool ok = true;
  bool airborne = n.airborne;
  int changes = 0;
  for (const auto& q : samples_) {
    const bool now = q.z() >= c_.z_threshold_m;
    if (now != airborne) {
      ++changes;
      if (now && !goal_airborne_) ok = false;
      airborne = now;
    }
  }
  return ok && changes <= 1;
}

bool KinodynamicHybridSearch::Run::shot_collision_free() const {
  for (size_t k = 0; k < samples_.size(); ++k) {
    // The goal may sit closer than the margin; only the last stretch is exempt from it.
    const bool near_goal = (samples_[k] - goal_).norm() < c_.clearance_margin_m + c_.resolution_m;
    if (near_goal ? env_.is_occupied(samples_[k]) : blocked(samples_[k])) return false;
  }
  return true;
}

bool KinodynamicHybridSearch::Run::analytic_expand(const Node& n, bool is_root) {
  const auto& c = c_;
  const double distance = (goal_ - n.position_m).norm();
  if (!is_root && distance > c.shot_trigger_distance_m) return false;
  double t_star = 0.0;
  obvp_min_cost(n.position_m, n.velocity_mps, goal_, zero_, c.time_weight, distance / min_speed_,
                &t_star);
  for (const double scale : kShotDurationScales) {
    const CubicShot shot = make_cubic_shot(n.position_m, n.velocity_mps, goal_, zero_, t_star * scale);
    const double T = shot.duration_s;
    const double a_limit = c.max_acceleration_mps2 * (1.0 + 1e-6);
    if (shot.acceleration(0.0).norm() > a_limit || shot.acceleration(T).norm() > a_limit) continue;
    // Conservative path-length bound from sampled speeds (speed is a quadratic in t).
    double max_speed = 0.0;
    constexpr int kSpeedSamples = 16;
    for (int k = 0; k <= kSpeedSamples; ++k) {
      max_speed = std::max(max_speed, shot.velocity(T * k / kSpeedSamples).norm());
    }
    if (max_speed > v_limit_) continue;
    const int count = std::max(kSpeedSamples, static_cast<int>(std::ceil(max_speed * T / c.collision_step_m)));
    samples_.clear();
    bool ok = true;
    for (int k = 0; k <= count && ok; ++k) {
      const double t = T * k / count;
      const Eigen::Vector3d q = shot.position(t);
      if (q.z() < -kGroundToleranceM || shot.velocity(t).norm() > v_limit_) ok = false;
      samples_.push_back(q);
    }
    if (!ok) continue;
    if (hyfcq_ && !shot_mode_changes_ok(n)) continue;
    if (!shot_collision_free()) continue;
    if (hyfcq_) {
      std::optional<double> heading = n.airborne ? std::nullopt : n.heading_rad;
      if (c.crawl_limit_check && !crawl_limit_ok(samples_, c.z_threshold_m, c.min_turning_radius_m, heading)) {
        continue;
      }
    }
    found_shot_ = shot;
    return true;
  }
  return false;
}

void KinodynamicHybridSearch::Run::expand() {
  const auto& c = c_;
  const Node& current = current_;
  const double tau = tau_;
  candidates_.clear();
  const bool aerial = current.position_m.z() >= c.z_threshold_m;
  const auto& inputs = aerial ? aerial_inputs_ : terrestrial_inputs_;
  const double cy = std::cos(current.yaw_rad);
  const double sy = std::sin(current.yaw_rad);
  const bool body_frame = !aerial && hyfcq_;
  const double forward_speed = cy * current.velocity_mps.x() + sy * current.velocity_mps.y();
  const double min_forward_m = 0.5 * c.min_forward_input_steps * c.max_acceleration_mps2 /
                               c.input_resolution * tau * tau;
  const double parent_penalty = tan_penalty(c, current);
  for (size_t i = 0; i < inputs.size(); ++i) {
    const Eigen::Vector3d& u_in = inputs[i];
    Eigen::Vector3d u = u_in;
    if (body_frame) {
      if (!c.literal_forward_inputs &&
          forward_speed * tau + 0.5 * u_in.x() * tau * tau < min_forward_m - 1e-12) {
        ++rejected_.alpha;
        continue;  // body-frame forward displacement below the alpha minimum
      }
      u = Eigen::Vector3d(cy * u_in.x() - sy * u_in.y(), sy * u_in.x() + cy * u_in.y(), u_in.z());
    }
    Node n;
    n.input_mps2 = u;
    n.duration_s = tau;
    n.position_m = current.position_m + current.velocity_mps * tau + 0.5 * u * tau * tau;
    n.velocity_mps = current.velocity_mps + u * tau;
    // Children no choice could make feasible (over v_max, end below the ground) are dropped
    // here, before Prune(), so they cannot shadow a feasible sibling in the same key.
    if (n.velocity_mps.norm() > v_limit_ || n.position_m.z() < -kGroundToleranceM) {
      ++rejected_.limits;
      continue;
    }
    n.airborne = n.position_m.z() >= c.z_threshold_m;
    const Eigen::Vector2d disp = (n.position_m - current.position_m).head<2>();
    n.yaw_rad = disp.norm() > kYawFromDisplacementM ? std::atan2(disp.y(), disp.x())
                                                    : current.yaw_rad;  // eq. 16D
    if (!key_of(n.position_m, n.airborne, n.yaw_rad, &n.key) || n.key == current.key) {
      ++rejected_.outside;  // outside the grid, or the same voxel as the parent
      continue;
    }
    const double edge = (u.squaredNorm() + c.time_weight) * tau;
    if (hyfcq_) {
      n.g_air = n.airborne ? c.air_cost : 0.0;
      n.g_c = n.g_air + current.g_c + edge;
      if (n.airborne != current.airborne) n.g_c += c.transition_cost;
    } else {
      n.g_c = current.g_c + edge - parent_penalty + tan_penalty(c, n);
    }
    n.parent = current_index_;
    n.f_c = n.g_c + heuristic(n);
    candidates_.push_back(n);
  }
}

void KinodynamicHybridSearch::Run::prune() {
  const auto& candidates = candidates_;
  order_.resize(candidates.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int32_t>(i);
  std::sort(order_.begin(), order_.end(), [&candidates](int32_t a, int32_t b) {
    const Node& na = candidates[a];
    const Node& nb = candidates[b];
    if (na.key != nb.key) return na.key < nb.key;
    if (na.f_c != nb.f_c) return na.f_c < nb.f_c;
    return a < b;
  });
  survivors_.clear();
  for (size_t i = 0; i < order_.size(); ++i) {
    if (i == 0 || candidates[order_[i]].key != candidates[order_[i - 1]].key) {
      survivors_.push_back(order_[i]);
    }
  }
  std::sort(survivors_.begin(), survivors_.end());
}

void KinodynamicHybridSearch::Run::add_feasible_children() {
  for (const int32_t survivor : survivors_) {
    Node& n = candidates_[survivor];
    const auto it = table_.find(n.key);
    if (it != table_.end() && nodes_[it->second].closed) {  // C.contain(n_i)
      ++rejected_.visited;
      continue;
    }
    if (!check_feasible(current_, n)) continue;
    if (it == table_.end()) {  // P.add(n_i)
      nodes_.push_back(n);
      const int32_t index = static_cast<int32_t>(nodes_.size() - 1);
      table_.emplace(n.key, index);
      open_.push({n.f_c, sequence_++, index});
      ++result_.nodes_generated;
    } else if (n.g_c < nodes_[it->second].g_c) {  // better path to an open node
      nodes_[it->second] = n;
      open_.push({n.f_c, sequence_++, it->second});
    }
  }
}

SearchResult KinodynamicHybridSearch::Run::retrieve_path() {
  std::vector<int32_t> chain;
  for (int32_t i = current_index_; i >= 0; i = nodes_[i].parent) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  for (size_t k = 1; k < chain.size(); ++k) {
    const Node& parent = nodes_[nodes_[chain[k]].parent];
    const Node& node = nodes_[chain[k]];
    result_.path.primitives.push_back(
        {parent.position_m, parent.velocity_mps, node.input_mps2, node.duration_s});
  }
  result_.path.shot = found_shot_;
  result_.reached_by_shot = found_shot_.has_value();
  result_.status = SearchStatus::kSolved;
  result_.reason = found_shot_ ? "reached by analytic expansion" : "reached goal voxel";
  return result_;
}

}  // namespace hyfcq::hybrid_planner
