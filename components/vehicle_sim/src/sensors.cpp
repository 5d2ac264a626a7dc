#include "hyfcq/vehicle_sim/sensors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/splitmix64.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr uint64_t kTwoTo53 = uint64_t{1} << 53;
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

double NoiseSource::uniform01() {
  return static_cast<double>(engine_() >> 11) / static_cast<double>(kTwoTo53);
}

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
  const double fx = 0.5 * config.width_px / std::tan(0.5 * config.horizontal_fov_rad);
  const double fy = 0.5 * config.height_px / std::tan(0.5 * config.vertical_fov_rad);
  const double cx = 0.5 * config.width_px;
  const double cy = 0.5 * config.height_px;
  rays_sensor_.reserve(static_cast<size_t>(config.width_px) * config.height_px);
  double min_axis_cos = 1.0;
  for (int v = 0; v < config.height_px; ++v) {
    for (int u = 0; u < config.width_px; ++u) {
      // Image u to the right = sensor -y; image v down = sensor -z.
      const Eigen::Vector3d d =
          Eigen::Vector3d(1.0, -(u + 0.5 - cx) / fx, -(v + 0.5 - cy) / fy).normalized();
      rays_sensor_.push_back(d);
      min_axis_cos = std::min(min_axis_cos, d.x());
    }
  }
  max_ray_length_m_ = config.max_depth_m / min_axis_cos;
  // Inward normals (sensor frame) of the frustum side planes, slightly widened, and the plane
  // through the optical centre facing forward.
  constexpr double kCullMargin_rad = 0.02;
  const double a = 0.5 * config.horizontal_fov_rad + kCullMargin_rad;
  const double b = 0.5 * config.vertical_fov_rad + kCullMargin_rad;
  frustum_normals_sensor_ = {Eigen::Vector3d(std::sin(a), -std::cos(a), 0.0),
                             Eigen::Vector3d(std::sin(a), std::cos(a), 0.0),
                             Eigen::Vector3d(std::sin(b), 0.0, -std::cos(b)),
                             Eigen::Vector3d(std::sin(b), 0.0, std::cos(b)),
                             Eigen::Vector3d(1.0, 0.0, 0.0)};
  mount_attitude_ =
      Eigen::Quaterniond(Eigen::AngleAxisd(config.mount_pitch_rad, Eigen::Vector3d::UnitY()));
}

void DepthCamera::sensor_pose(const TruthState& truth, Eigen::Vector3d& position_m,
                              Eigen::Quaterniond& attitude) const {
  position_m = truth.position_m + truth.attitude * config_.mount_position_m;
  attitude = (truth.attitude * mount_attitude_).normalized();
}

template <typename OnHit>
void DepthCamera::cast_rays(const Scenario& scenario, const Eigen::Vector3d& origin,
                            const Eigen::Matrix3d& R, OnHit&& on_hit) {
  // Only obstacles within reach and inside the view frustum can be hit: cast against a culled
  // copy of the scene (bounding spheres against the four side planes and the image plane).
  std::array<Eigen::Vector3d, 5> inward;  // world-frame inward normals of planes through origin
  for (size_t i = 0; i < frustum_normals_sensor_.size(); ++i) {
    inward[i] = R * frustum_normals_sensor_[i];
  }
  const auto visible = [&](const Eigen::Vector3d& center, double radius, double distance) {
    if (distance > max_ray_length_m_) return false;
    const Eigen::Vector3d rel = center - origin;
    for (const auto& n : inward) {
      if (n.dot(rel) < -radius) return false;
    }
    return true;
  };
  Scenario local;
  for (const auto& b : scenario.boxes) {
    const Eigen::Vector3d nearest = origin.cwiseMax(b.min_corner_m).cwiseMin(b.max_corner_m);
    const Eigen::Vector3d center = 0.5 * (b.min_corner_m + b.max_corner_m);
    const double radius = 0.5 * (b.max_corner_m - b.min_corner_m).norm();
    if (visible(center, radius, (origin - nearest).norm())) local.boxes.push_back(b);
  }
  for (const auto& c : scenario.cylinders) {
    const double dr = std::max(0.0, (origin.head<2>() - c.center_xy_m).norm() - c.radius_m);
    const double dz = std::max({0.0, c.z_min_m - origin.z(), origin.z() - c.z_max_m});
    const double half_h = 0.5 * (c.z_max_m - c.z_min_m);
    const Eigen::Vector3d center(c.center_xy_m.x(), c.center_xy_m.y(), c.z_min_m + half_h);
    if (visible(center, std::hypot(c.radius_m, half_h), std::hypot(dr, dz))) {
      local.cylinders.push_back(c);
    }
  }

  for (size_t i = 0; i < rays_sensor_.size(); ++i) {
    const Eigen::Vector3d& ray = rays_sensor_[i];
    const Eigen::Vector3d dir = R * ray;
    const double reach = config_.max_depth_m / ray.x();
    const auto range = local.ray_cast(origin, dir, reach);
    if (!range) continue;
    const Eigen::Vector3d hit = origin + *range * dir;
    if (!config_.include_ground_points && hit.z() <= 1e-6 && local.obstacle_distance(hit) > 1e-6) {
      continue;
    }
    on_hit(static_cast<int>(i), *range, dir);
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
