#include "hyfcq/vehicle_sim/sensors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/ray_primitives.hpp"
#include "hyfcq/common/splitmix64.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr uint64_t kTwoTo53 = uint64_t{1} << 53;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Sub-stream ids (derive_seed of the sensor's own seed) of the optional effects.
constexpr uint64_t kVioEffectsStream = 1001;
constexpr uint64_t kImuBiasStream = 1002;

/// Uniform in [-bound, bound] per axis.
Eigen::Vector3d uniform_symmetric3(NoiseSource& noise, double bound) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = bound * (2.0 * noise.uniform01() - 1.0);
  return v;
}

int64_t period_from_rate(double rate_hz, const char* what) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument(std::string(what) + ": rate_hz must be finite and > 0");
  }
  return std::max<int64_t>(1, std::llround(kNsPerS / rate_hz));
}

/// Small rotation exp(delta) as a quaternion.
Eigen::Quaterniond small_rotation(const Eigen::Vector3d& delta_rad) {
  const double angle = delta_rad.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, delta_rad / angle));
}

}  // namespace

uint64_t derive_seed(uint64_t master_seed, uint64_t stream_id) {
  return splitmix64_mix(master_seed + kSplitmix64Gamma * (stream_id + 1));
}

namespace {

/// Uniform in [0, 1) from the top 53 bits of one engine draw.
template <typename Engine>
double uniform01_from(Engine& engine) {
  return static_cast<double>(engine() >> 11) / static_cast<double>(kTwoTo53);
}

}  // namespace

double NoiseSource::uniform01() { return uniform01_from(engine_); }

double NoiseSource::gaussian(double sigma) {
  if (sigma == 0.0) return 0.0;
  if (has_spare_) {
    has_spare_ = false;
    return sigma * spare_;
  }
  // Box-Muller; u1 in (0, 1] avoids log(0).
  const double u1 = 1.0 - uniform01();
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * kPi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return sigma * r * std::cos(a);
}

namespace {

/// Layers of the ziggurat of the unnormalised normal density exp(-x^2 / 2) (Marsaglia and
/// Tsang, "The ziggurat method for generating random variables", 2000): equal-area layers,
/// layer 0 being the base strip below the density at the tail start plus the tail beyond it.
constexpr int kZigguratLayers = 256;
/// Where the tail starts for 256 layers (the value closing the top layer at the density's peak).
constexpr double kZigguratTailStart = 3.6541528853610088;

double unnormalised_normal_density(double x) { return std::exp(-0.5 * x * x); }

/// Layer edges x_0 > x_1 = tail start > ... > x_256 = 0 and the density at each edge; layer i
/// is the rectangle [0, x_i] x [density_i, density_{i+1}] (layer 0: [0, x_0] x [0, density_1],
/// its part beyond x_1 standing for the tail).
struct Ziggurat {
  std::array<double, kZigguratLayers + 1> edge{};
  std::array<double, kZigguratLayers + 1> density{};
  /// edge / 2^53 (exact): a 53-bit integer times it is the abscissa edge * uniform01.
  std::array<double, kZigguratLayers + 1> edge_per_ulp{};
};

const Ziggurat& ziggurat() {
  static const Ziggurat table = [] {
    Ziggurat z;
    const double r = kZigguratTailStart;
    const double tail_area = std::sqrt(0.5 * kPi) * std::erfc(r / std::sqrt(2.0));
    const double layer_area = r * unnormalised_normal_density(r) + tail_area;
    z.edge[0] = layer_area / unnormalised_normal_density(r);
    z.edge[1] = r;
    for (int i = 1; i + 1 < kZigguratLayers; ++i) {
      const double next_density = unnormalised_normal_density(z.edge[i]) + layer_area / z.edge[i];
      z.edge[i + 1] = std::sqrt(-2.0 * std::log(next_density));
    }
    z.edge[kZigguratLayers] = 0.0;
    for (int i = 0; i <= kZigguratLayers; ++i) {
      z.density[i] = unnormalised_normal_density(z.edge[i]);
      z.edge_per_ulp[i] = z.edge[i] / static_cast<double>(kTwoTo53);
    }
    return z;
  }();
  return table;
}

/// The rare part of a ziggurat draw whose abscissa x lies beyond the inner edge of its layer:
/// the tail sample (layer 0) or the wedge test. True with the magnitude in `accepted`; false
/// when the draw is rejected (the caller starts again).
template <typename Engine>
[[gnu::noinline]] bool ziggurat_outer_draw(const Ziggurat& z, Engine& engine, int layer, double x,
                                           double& accepted) {
  if (layer == 0) {
    // Tail beyond r (Marsaglia 1964): r + e1 / r with e1, e2 exponential, 2 e2 > (e1 / r)^2.
    const double r = z.edge[1];
    double excess = 0.0;
    double exponential = 0.0;
    do {
      excess = -std::log(1.0 - uniform01_from(engine)) / r;
      exponential = -std::log(1.0 - uniform01_from(engine));
    } while (2.0 * exponential < excess * excess);
    accepted = r + excess;
    return true;
  }
  // Wedge between the layer's inner edge and its outer edge: accept under the density.
  const double y =
      z.density[layer] + uniform01_from(engine) * (z.density[layer + 1] - z.density[layer]);
  accepted = x;
  return y < unnormalised_normal_density(x);
}

/// Zero-mean normal with standard deviation sigma (!= 0) by the ziggurat: one draw of `engine`
/// (bits 0-7 the layer, bit 8 the sign, the top 53 bits the abscissa), more in ~1 % of cases.
template <typename Engine>
double ziggurat_gaussian(const Ziggurat& z, Engine& engine, double sigma) {
  constexpr std::array<double, 2> kSigns{1.0, -1.0};  // a load, not a 50 % mispredicted branch
  for (;;) {
    const uint64_t bits = engine();
    const int layer = static_cast<int>(bits & 0xFF);
    const double sign = kSigns[(bits >> 8) & 1] * sigma;
    const double x = z.edge_per_ulp[layer] * static_cast<double>(bits >> 11);
    if (x < z.edge[layer + 1]) return sign * x;  // under the density for the whole layer
    double accepted = 0.0;
    if (ziggurat_outer_draw(z, engine, layer, x, accepted)) return sign * accepted;
  }
}

}  // namespace

double NoiseSource::fast_gaussian(double sigma) {
  return sigma == 0.0 ? 0.0 : ziggurat_gaussian(ziggurat(), engine_, sigma);
}

double DepthNoiseSource::gaussian(double sigma) {
  return sigma == 0.0 ? 0.0 : ziggurat_gaussian(ziggurat(), engine_, sigma);
}

// ------------------------------------------------------------------------------- odometry

OdometrySensor::OdometrySensor(const OdometryConfig& config, uint64_t seed)
    : config_(config),
      period_ns_(period_from_rate(config.rate_hz, "OdometryConfig")),
      latency_ns_(std::llround(config.latency_s * kNsPerS)),
      noise_(seed),
      vio_noise_(derive_seed(seed, kVioEffectsStream)) {
  if (!(config.latency_s >= 0.0) || !(config.sigma_position_m >= 0.0) ||
      !(config.sigma_velocity_mps >= 0.0) || !(config.sigma_yaw_rad >= 0.0) ||
      !(config.sigma_tilt_rad >= 0.0) || !(config.sigma_rate_radps >= 0.0)) {
    throw std::invalid_argument("OdometryConfig: latency and sigmas must be >= 0");
  }
  if (!(config.latency_jitter_s >= 0.0) || !(config.drift_position_m_per_sqrt_s >= 0.0) ||
      !(config.drift_yaw_rad_per_sqrt_s >= 0.0) || !(std::abs(config.scale_error) < 1.0) ||
      !(config.dropout_rate_hz >= 0.0) || !(config.dropout_duration_s > 0.0) ||
      !(config.outlier_probability >= 0.0 && config.outlier_probability <= 1.0) ||
      !(config.outlier_magnitude_m >= 0.0)) {
    throw std::invalid_argument(
        "OdometryConfig: VIO effects need jitter, drift, rates >= 0, |scale_error| < 1, "
        "dropout_duration > 0, outlier_probability in [0, 1]");
  }
  vio_active_ = config.latency_jitter_s > 0.0 || config.drift_position_m_per_sqrt_s > 0.0 ||
                config.drift_yaw_rad_per_sqrt_s > 0.0 || config.scale_error != 0.0 ||
                config.dropout_rate_hz > 0.0 || config.outlier_probability > 0.0;
}

bool OdometrySensor::apply_vio_effects(OdometrySample& s, const TruthState& truth, int64_t t_ns) {
  if (!has_origin_) {
    has_origin_ = true;
    origin_m_ = truth.position_m;
    last_sample_ns_ = t_ns;
  }
  const double dt_s = static_cast<double>(std::max<int64_t>(0, t_ns - last_sample_ns_)) / kNsPerS;
  last_sample_ns_ = t_ns;
  // Drift: random walks of the estimate's position offset and yaw (about the start point).
  const double sqrt_dt = std::sqrt(dt_s);
  drift_position_m_ += vio_noise_.gaussian3(config_.drift_position_m_per_sqrt_s * sqrt_dt);
  drift_yaw_rad_ += vio_noise_.gaussian(config_.drift_yaw_rad_per_sqrt_s * sqrt_dt);
  const Eigen::Matrix3d yaw_drift =
      Eigen::AngleAxisd(drift_yaw_rad_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double scale = 1.0 + config_.scale_error;
  s.position_m = origin_m_ + scale * (yaw_drift * (s.position_m - origin_m_)) + drift_position_m_;
  s.velocity_mps = scale * (yaw_drift * s.velocity_mps);
  s.attitude = (Eigen::Quaterniond(yaw_drift) * s.attitude).normalized();
  // Outliers: a rare jump of fixed size in a random direction.
  if (config_.outlier_probability > 0.0 && vio_noise_.uniform01() < config_.outlier_probability) {
    Eigen::Vector3d direction = vio_noise_.gaussian3(1.0);
    if (direction.norm() < 1e-9) direction = Eigen::Vector3d::UnitX();
    s.position_m += config_.outlier_magnitude_m * direction.normalized();
    ++outliers_;
  }
  // Latency jitter, never overtaking an earlier sample.
  if (config_.latency_jitter_s > 0.0) {
    const int64_t jitter_ns =
        std::llround(config_.latency_jitter_s * vio_noise_.uniform01() * kNsPerS);
    s.timestamp_ns = std::max(t_ns + latency_ns_ + jitter_ns, last_release_ns_);
  }
  last_release_ns_ = s.timestamp_ns;
  // Dropout bursts (Poisson starts, exponential lengths).
  if (t_ns < dropout_until_ns_) {
    ++dropped_;
    return false;
  }
  if (config_.dropout_rate_hz > 0.0 &&
      vio_noise_.uniform01() < 1.0 - std::exp(-config_.dropout_rate_hz * dt_s)) {
    const double length_s = -config_.dropout_duration_s * std::log(1.0 - vio_noise_.uniform01());
    dropout_until_ns_ = t_ns + std::llround(length_s * kNsPerS);
    ++bursts_;
    ++dropped_;
    return false;
  }
  return true;
}

void OdometrySensor::sample(const TruthState& truth, int64_t t_ns) {
  OdometrySample s;
  s.timestamp_sample_ns = t_ns;
  s.timestamp_ns = t_ns + latency_ns_;
  s.position_m = truth.position_m + noise_.gaussian3(config_.sigma_position_m);
  const Eigen::Vector3d delta(noise_.gaussian(config_.sigma_tilt_rad),
                              noise_.gaussian(config_.sigma_tilt_rad),
                              noise_.gaussian(config_.sigma_yaw_rad));
  s.attitude = (truth.attitude * small_rotation(delta)).normalized();
  s.velocity_mps = truth.velocity_mps + noise_.gaussian3(config_.sigma_velocity_mps);
  s.body_rates_radps = truth.body_rates_radps + noise_.gaussian3(config_.sigma_rate_radps);
  s.position_variance_m2.setConstant(config_.sigma_position_m * config_.sigma_position_m);
  s.orientation_variance_rad2 = Eigen::Vector3d(config_.sigma_tilt_rad * config_.sigma_tilt_rad,
                                                config_.sigma_tilt_rad * config_.sigma_tilt_rad,
                                                config_.sigma_yaw_rad * config_.sigma_yaw_rad);
  s.velocity_variance_m2ps2.setConstant(config_.sigma_velocity_mps * config_.sigma_velocity_mps);
  if (vio_active_ && !apply_vio_effects(s, truth, t_ns)) return;
  in_flight_.push_back(s);
}

void OdometrySensor::collect(int64_t now_ns, std::vector<OdometrySample>& out) {
  while (!in_flight_.empty() && in_flight_.front().timestamp_ns <= now_ns) {
    out.push_back(in_flight_.front());
    in_flight_.pop_front();
  }
}

// ------------------------------------------------------------------------------- IMU

ImuSensor::ImuSensor(const ImuConfig& config, uint64_t seed)
    : config_(config),
      period_ns_(period_from_rate(config.rate_hz, "ImuConfig")),
      noise_(seed),
      bias_noise_(derive_seed(seed, kImuBiasStream)) {
  if (!(config.sigma_accel_mps2 >= 0.0) || !(config.sigma_gyro_radps >= 0.0)) {
    throw std::invalid_argument("ImuConfig: sigmas must be >= 0");
  }
  if (!(config.accel_bias_mps2 >= 0.0) || !(config.gyro_bias_radps >= 0.0) ||
      !(config.accel_bias_walk_mps2_per_sqrt_s >= 0.0) ||
      !(config.gyro_bias_walk_radps_per_sqrt_s >= 0.0)) {
    throw std::invalid_argument("ImuConfig: biases and bias walks must be >= 0");
  }
  bias_active_ = config.accel_bias_mps2 > 0.0 || config.gyro_bias_radps > 0.0 ||
                 config.accel_bias_walk_mps2_per_sqrt_s > 0.0 ||
                 config.gyro_bias_walk_radps_per_sqrt_s > 0.0;
  if (bias_active_) {
    accel_bias_mps2_ = uniform_symmetric3(bias_noise_, config.accel_bias_mps2);
    gyro_bias_radps_ = uniform_symmetric3(bias_noise_, config.gyro_bias_radps);
  }
}

ImuSample ImuSensor::sample(const TruthState& truth, int64_t t_ns, double gravity_mps2) {
  ImuSample s;
  s.timestamp_ns = t_ns;
  const Eigen::Vector3d specific_world =
      truth.acceleration_mps2 + Eigen::Vector3d(0.0, 0.0, gravity_mps2);
  s.specific_force_mps2 =
      truth.attitude.conjugate() * specific_world + noise_.gaussian3(config_.sigma_accel_mps2);
  s.angular_velocity_radps = truth.body_rates_radps + noise_.gaussian3(config_.sigma_gyro_radps);
  if (bias_active_) {
    const double sqrt_dt = std::sqrt(static_cast<double>(period_ns_) / kNsPerS);
    accel_bias_mps2_ += bias_noise_.gaussian3(config_.accel_bias_walk_mps2_per_sqrt_s * sqrt_dt);
    gyro_bias_radps_ += bias_noise_.gaussian3(config_.gyro_bias_walk_radps_per_sqrt_s * sqrt_dt);
    s.specific_force_mps2 += accel_bias_mps2_;
    s.angular_velocity_radps += gyro_bias_radps_;
  }
  return s;
}

// ------------------------------------------------------------------------------- depth camera

DepthCamera::DepthCamera(const DepthCameraConfig& config, uint64_t seed)
    : config_(config),
      period_ns_(period_from_rate(config.rate_hz, "DepthCameraConfig")),
      noise_(seed) {
  if (config.width_px <= 0 || config.height_px <= 0 || config.width_px > 4096 ||
      config.height_px > 4096) {
    throw std::invalid_argument("DepthCameraConfig: resolution must be in 1..4096");
  }
  if (!(config.horizontal_fov_rad > 0.0 && config.horizontal_fov_rad < kPi) ||
      !(config.vertical_fov_rad > 0.0 && config.vertical_fov_rad < kPi)) {
    throw std::invalid_argument("DepthCameraConfig: FOV must be in (0, pi)");
  }
  if (!(config.min_depth_m >= 0.0) || !(config.max_depth_m > config.min_depth_m) ||
      !(config.noise_coeff_per_m >= 0.0)) {
    throw std::invalid_argument("DepthCameraConfig: need 0 <= min_depth < max_depth, coeff >= 0");
  }
  focal_u_px_ = 0.5 * config.width_px / std::tan(0.5 * config.horizontal_fov_rad);
  focal_v_px_ = 0.5 * config.height_px / std::tan(0.5 * config.vertical_fov_rad);
  const double cx = 0.5 * config.width_px;
  const double cy = 0.5 * config.height_px;
  rays_sensor_.reserve(static_cast<size_t>(config.width_px) * config.height_px);
  for (int v = 0; v < config.height_px; ++v) {
    for (int u = 0; u < config.width_px; ++u) {
      // Image u to the right = sensor -y; image v down = sensor -z.
      const Eigen::Vector3d d =
          Eigen::Vector3d(1.0, -(u + 0.5 - cx) / focal_u_px_, -(v + 0.5 - cy) / focal_v_px_)
              .normalized();
      rays_sensor_.push_back(d);
      min_axis_cos_ = std::min(min_axis_cos_, d.x());
    }
  }
  max_ray_length_m_ = config.max_depth_m / min_axis_cos_;
  mount_attitude_ =
      Eigen::Quaterniond(Eigen::AngleAxisd(config.mount_pitch_rad, Eigen::Vector3d::UnitY()));
}

void DepthCamera::sensor_pose(const TruthState& truth, Eigen::Vector3d& position_m,
                              Eigen::Quaterniond& attitude) const {
  position_m = truth.position_m + truth.attitude * config_.mount_position_m;
  attitude = (truth.attitude * mount_attitude_).normalized();
}

namespace {

/// Margin [m] of the reach tests of the culling (well above the rounding of the distances).
constexpr double kCullMargin_m = 1e-6;
/// Relative margin of the far depth plane of the footprint.
constexpr double kFarPlaneMargin = 1e-6;
/// The ground-return filter's tolerances (a hit at z <= this with no obstacle within it).
constexpr double kGroundTolerance_m = 1e-6;

}  // namespace

DepthCamera::PixelRect DepthCamera::footprint(const Eigen::Vector3d& min_rel_m,
                                              const Eigen::Vector3d& max_rel_m, double distance_m,
                                              const Eigen::Matrix3d& rotation) const {
  const PixelRect whole_image{0, config_.width_px - 1, 0, config_.height_px - 1};
  if (distance_m < kCullMargin_m) return whole_image;
  // A hit at range t has depth >= t * min_axis_cos >= distance * min_axis_cos, and <= max depth:
  // clip the box to the slab between those depth planes and project the clipped polytope's
  // vertices (its corners inside the slab and its edges' crossings of the two planes).
  const double near_depth_m = 0.5 * distance_m * min_axis_cos_;
  const double far_depth_m = config_.max_depth_m * (1.0 + kFarPlaneMargin) + kCullMargin_m;
  std::array<Eigen::Vector3d, 8> corners;  // sensor frame
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner_rel((k & 1) ? max_rel_m.x() : min_rel_m.x(),
                                     (k & 2) ? max_rel_m.y() : min_rel_m.y(),
                                     (k & 4) ? max_rel_m.z() : min_rel_m.z());
    corners[k] = rotation.transpose() * corner_rel;
  }
  double u_lo = kInfinity;
  double u_hi = -kInfinity;
  double v_lo = kInfinity;
  double v_hi = -kInfinity;
  const auto add_vertex = [&](const Eigen::Vector3d& p) {
    // Pixel u's ray passes through image coordinate u + 0.5 = cx - fx * y / x.
    const double u = 0.5 * config_.width_px - focal_u_px_ * p.y() / p.x();
    const double v = 0.5 * config_.height_px - focal_v_px_ * p.z() / p.x();
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  };
  for (int k = 0; k < 8; ++k) {
    const double depth = corners[k].x();
    if (depth >= near_depth_m && depth <= far_depth_m) add_vertex(corners[k]);
    for (int axis_bit = 1; axis_bit < 8; axis_bit <<= 1) {
      if (k & axis_bit) continue;  // each edge once, from its lower corner
      const Eigen::Vector3d& a = corners[k];
      const Eigen::Vector3d& b = corners[k | axis_bit];
      for (const double plane : {near_depth_m, far_depth_m}) {
        if ((a.x() - plane) * (b.x() - plane) < 0.0) {
          add_vertex(a + ((plane - a.x()) / (b.x() - a.x())) * (b - a));
        }
      }
    }
  }
  if (!(u_lo <= u_hi) || !(v_lo <= v_hi)) return PixelRect{};  // nothing between the planes
  // Pixel centres u + 0.5 in [u_lo, u_hi], one pixel of margin, clamped to the image.
  const auto to_pixels = [](double lo, double hi, int size) {
    const double first = std::max(0.0, std::floor(lo - 0.5) - 1.0);
    const double last = std::min(size - 1.0, std::ceil(hi - 0.5) + 1.0);
    return first <= last ? std::pair<int, int>(static_cast<int>(first), static_cast<int>(last))
                         : std::pair<int, int>(0, -1);
  };
  const auto [u_min, u_max] = to_pixels(u_lo, u_hi, config_.width_px);
  const auto [v_min, v_max] = to_pixels(v_lo, v_hi, config_.height_px);
  return PixelRect{u_min, u_max, v_min, v_max};
}

void DepthCamera::cull(const Scenario& scenario, const Eigen::Vector3d& origin,
                       const Eigen::Matrix3d& rotation) {
  frame_boxes_.clear();
  frame_cylinders_.clear();
  near_scene_.boxes.clear();
  near_scene_.cylinders.clear();
  const auto distance_to = [](const Eigen::Vector3d& min_rel, const Eigen::Vector3d& max_rel) {
    return min_rel.cwiseMax(0.0).cwiseMin(max_rel).norm();
  };
  for (const auto& box : scenario.boxes) {
    FrameBox b{box.min_corner_m - origin, box.max_corner_m - origin, {}, 0.0};
    b.distance_m = distance_to(b.min_rel_m, b.max_rel_m);
    if (b.distance_m > max_ray_length_m_ + kCullMargin_m) continue;
    if (!config_.include_ground_points) near_scene_.boxes.push_back(box);
    b.pixels = footprint(b.min_rel_m, b.max_rel_m, b.distance_m, rotation);
    if (!b.pixels.empty()) frame_boxes_.push_back(b);
  }
  for (const auto& cylinder : scenario.cylinders) {
    // Culled by its bounding box.
    const Eigen::Vector3d bound_min(cylinder.center_xy_m.x() - cylinder.radius_m,
                                    cylinder.center_xy_m.y() - cylinder.radius_m, cylinder.z_min_m);
    const Eigen::Vector3d bound_max(cylinder.center_xy_m.x() + cylinder.radius_m,
                                    cylinder.center_xy_m.y() + cylinder.radius_m, cylinder.z_max_m);
    const Eigen::Vector3d min_rel = bound_min - origin;
    const Eigen::Vector3d max_rel = bound_max - origin;
    FrameCylinder c;
    c.distance_m = distance_to(min_rel, max_rel);
    if (c.distance_m > max_ray_length_m_ + kCullMargin_m) continue;
    if (!config_.include_ground_points) near_scene_.cylinders.push_back(cylinder);
    c.pixels = footprint(min_rel, max_rel, c.distance_m, rotation);
    if (c.pixels.empty()) continue;
    c.axis_offset_m = origin.head<2>() - cylinder.center_xy_m;
    c.radius_sq_m2 = cylinder.radius_m * cylinder.radius_m;
    c.offset_sq_minus_radius_sq_m2 = c.axis_offset_m.squaredNorm() - c.radius_sq_m2;
    c.z_min_m = cylinder.z_min_m;
    c.z_max_m = cylinder.z_max_m;
    c.contains_origin = c.offset_sq_minus_radius_sq_m2 <= 0.0 && origin.z() >= cylinder.z_min_m &&
                        origin.z() <= cylinder.z_max_m;
    frame_cylinders_.push_back(c);
  }
  const auto nearer = [](const auto& a, const auto& b) { return a.distance_m < b.distance_m; };
  std::sort(frame_boxes_.begin(), frame_boxes_.end(), nearer);
  std::sort(frame_cylinders_.begin(), frame_cylinders_.end(), nearer);
}

double DepthCamera::ray_cylinder_entry(const FrameCylinder& c, double origin_z_m,
                                       const Eigen::Vector3d& dir, double max_range_m) {
  if (c.contains_origin) return 0.0;
  return hyfcq::ray_cylinder_entry(c.axis_offset_m, c.radius_sq_m2, c.offset_sq_minus_radius_sq_m2,
                                   c.z_min_m, c.z_max_m, origin_z_m, dir, max_range_m);
}

template <typename OnHit>
void DepthCamera::cast_rays(const Scenario& scenario, const Eigen::Vector3d& origin,
                            const Eigen::Matrix3d& R, OnHit&& on_hit) {
  if (!origin.allFinite() || !R.allFinite()) return;
  // Per frame: the obstacles within reach whose projection meets the image, each with the
  // pixel rectangle it covers; per row, the ones covering it. A ray is tested against the
  // ground plane and the obstacles of its row whose rectangle holds its pixel.
  cull(scenario, origin, R);
  const int width = config_.width_px;
  for (int v = 0; v < config_.height_px; ++v) {
    row_boxes_.clear();
    row_cylinders_.clear();
    for (const auto& b : frame_boxes_) {
      if (v >= b.pixels.v_min && v <= b.pixels.v_max) row_boxes_.push_back(&b);
    }
    for (const auto& c : frame_cylinders_) {
      if (v >= c.pixels.v_min && v <= c.pixels.v_max) row_cylinders_.push_back(&c);
    }
    for (int u = 0; u < width; ++u) {
      const int pixel_index = v * width + u;
      const Eigen::Vector3d& ray = rays_sensor_[pixel_index];
      const Eigen::Vector3d dir = R * ray;
      const double reach_m = config_.max_depth_m / ray.x();
      // Ground plane z = 0 (solid below).
      double best = kInfinity;
      if (origin.z() < 0.0) {
        best = 0.0;
      } else if (dir.z() < -kRayParallelEps) {
        best = -origin.z() / dir.z();
      }
      if (!row_boxes_.empty()) {
        const Eigen::Vector3d inv_dir = dir.cwiseInverse();
        for (const FrameBox* b : row_boxes_) {
          if (u < b->pixels.u_min || u > b->pixels.u_max) continue;
          best = std::min(best, ray_box_entry(b->min_rel_m, b->max_rel_m, dir, inv_dir,
                                              std::min(best, reach_m)));
        }
      }
      for (const FrameCylinder* c : row_cylinders_) {
        if (u < c->pixels.u_min || u > c->pixels.u_max) continue;
        best = std::min(best, ray_cylinder_entry(*c, origin.z(), dir, std::min(best, reach_m)));
      }
      if (!(best <= reach_m)) continue;
      if (!config_.include_ground_points) {
        const Eigen::Vector3d hit = origin + best * dir;
        if (hit.z() <= kGroundTolerance_m &&
            near_scene_.obstacle_distance(hit) > kGroundTolerance_m) {
          continue;
        }
      }
      on_hit(pixel_index, best, dir);
    }
  }
}

DepthFrame DepthCamera::capture(const Scenario& scenario, const TruthState& truth, int64_t t_ns) {
  DepthFrame frame;
  frame.timestamp_ns = t_ns;
  frame.width_px = config_.width_px;
  frame.height_px = config_.height_px;
  sensor_pose(truth, frame.sensor_position_m, frame.sensor_attitude);
  const Eigen::Vector3d origin = frame.sensor_position_m;
  frame.points_world_m.reserve(rays_sensor_.size() / 2);
  cast_rays(scenario, origin, frame.sensor_attitude.toRotationMatrix(),
            [&](int pixel_index, double range_m, const Eigen::Vector3d& dir) {
              const double axis_cos = rays_sensor_[pixel_index].x();
              const double depth = range_m * axis_cos;
              const double noisy =
                  depth + noise_.gaussian(config_.noise_coeff_per_m * depth * depth);
              if (noisy < config_.min_depth_m || noisy > config_.max_depth_m) return;
              frame.points_world_m.push_back((origin + (noisy / axis_cos) * dir).cast<float>());
            });
  return frame;
}

std::vector<DepthCamera::PixelDepth> DepthCamera::noise_free_depths(const Scenario& scenario,
                                                                    const TruthState& truth) {
  Eigen::Vector3d origin;
  Eigen::Quaterniond attitude;
  sensor_pose(truth, origin, attitude);
  std::vector<PixelDepth> depths;
  cast_rays(scenario, origin, attitude.toRotationMatrix(),
            [&](int pixel_index, double range_m, const Eigen::Vector3d&) {
              depths.push_back({pixel_index, range_m * rays_sensor_[pixel_index].x()});
            });
  return depths;
}

}  // namespace hyfcq::vehicle_sim
