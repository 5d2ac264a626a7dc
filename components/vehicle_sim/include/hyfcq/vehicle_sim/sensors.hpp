#pragma once
/// @file Simulated sensors: odometry (noise + latency), IMU (specific force + gyro with noise)
/// and a D435i-like depth camera ray-cast against the Scenario. Every noise source owns an engine
/// seeded from the simulator seed (std::mt19937_64; xoshiro256++ for the depth camera): same
/// seed => same samples.
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "hyfcq/common/scenario.hpp"
#include "hyfcq/vehicle_sim/sim_types.hpp"
#include "hyfcq/vehicle_sim/vehicle_config.hpp"
#include "hyfcq/vehicle_sim/xoshiro256.hpp"

namespace hyfcq::vehicle_sim {

/// Derives independent stream seeds from one master seed (splitmix64 finalizer).
uint64_t derive_seed(uint64_t master_seed, uint64_t stream_id);

/// Seeded Gaussian / uniform noise, portable across standard libraries (own Box-Muller).
class NoiseSource {
 public:
  explicit NoiseSource(uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform01();
  /// Zero-mean normal with standard deviation sigma (0 => exactly 0, no draw).
  double gaussian(double sigma);
  /// Zero-mean normal with standard deviation sigma by the ziggurat method: almost always one
  /// engine draw per sample, several times cheaper than gaussian(), same distribution, another
  /// sequence (0 => exactly 0, no draw).
  double fast_gaussian(double sigma);
  Eigen::Vector3d gaussian3(double sigma) {
    return {gaussian(sigma), gaussian(sigma), gaussian(sigma)};
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_{false};
  double spare_{0.0};
};

/// The depth camera's noise: the ziggurat of NoiseSource::fast_gaussian on a xoshiro256++ engine
/// (a few times cheaper per draw than std::mt19937_64); seeded and portable.
class DepthNoiseSource {
 public:
  explicit DepthNoiseSource(uint64_t seed) : engine_(seed) {}
  /// Zero-mean normal with standard deviation sigma (0 => exactly 0, no draw).
  double gaussian(double sigma);

 private:
  Xoshiro256PlusPlus engine_;
};

/// Odometry with white noise and a fixed latency; optionally VIO-like: latency jitter (order
/// kept), random-walk drift of position and yaw, a scale error, dropout bursts and outliers.
class OdometrySensor {
 public:
  /// @throws std::invalid_argument on a non-positive rate or negative latency / sigma.
  OdometrySensor(const OdometryConfig& config, uint64_t seed);
  int64_t period_ns() const { return period_ns_; }
  /// Measures the truth now (t_ns = truth time); the sample is released at t_ns + latency.
  void sample(const TruthState& truth, int64_t t_ns);
  /// Moves the samples released by now_ns into `out` (oldest first).
  void collect(int64_t now_ns, std::vector<OdometrySample>& out);

  /// Samples dropped by dropout bursts / corrupted by outliers, dropout bursts started.
  uint64_t dropped_samples() const { return dropped_; }
  uint64_t outlier_samples() const { return outliers_; }
  uint64_t dropout_bursts() const { return bursts_; }
  /// Current drift of the estimate (position offset [m], yaw offset [rad]).
  const Eigen::Vector3d& drift_position_m() const { return drift_position_m_; }
  double drift_yaw_rad() const { return drift_yaw_rad_; }

 private:
  /// Applies the VIO effects to a noisy sample; false = the sample is dropped.
  bool apply_vio_effects(OdometrySample& s, const TruthState& truth, int64_t t_ns);

  OdometryConfig config_;
  int64_t period_ns_;
  int64_t latency_ns_;
  NoiseSource noise_;
  std::deque<OdometrySample> in_flight_;
  // VIO effects (own noise stream so the white noise stays the same with them on or off).
  bool vio_active_{false};
  NoiseSource vio_noise_;
  bool has_origin_{false};
  Eigen::Vector3d origin_m_{Eigen::Vector3d::Zero()};
  int64_t last_sample_ns_{0};
  int64_t last_release_ns_{0};
  int64_t dropout_until_ns_{0};
  Eigen::Vector3d drift_position_m_{Eigen::Vector3d::Zero()};
  double drift_yaw_rad_{0.0};
  uint64_t dropped_{0};
  uint64_t outliers_{0};
  uint64_t bursts_{0};
};

/// IMU: accelerometer specific force and gyro in body FLU, white noise, no latency.
class ImuSensor {
 public:
  ImuSensor(const ImuConfig& config, uint64_t seed);
  int64_t period_ns() const { return period_ns_; }
  ImuSample sample(const TruthState& truth, int64_t t_ns, double gravity_mps2);
  /// Current biases (body FLU).
  const Eigen::Vector3d& accel_bias_mps2() const { return accel_bias_mps2_; }
  const Eigen::Vector3d& gyro_bias_radps() const { return gyro_bias_radps_; }

 private:
  ImuConfig config_;
  int64_t period_ns_;
  NoiseSource noise_;
  bool bias_active_{false};
  NoiseSource bias_noise_;  ///< own stream: the white noise is the same with biases on or off
  Eigen::Vector3d accel_bias_mps2_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d gyro_bias_radps_{Eigen::Vector3d::Zero()};
};

/// Pinhole depth camera: one ray per pixel against the scenario (boxes, cylinders and the
/// ground plane), so occlusion is exact. Depth = distance along the optical axis, clipped to
/// [min, max], noise sigma = coeff * depth^2 (DepthNoiseSource, in pixel order).
/// Points are returned in the world frame.
class DepthCamera {
 public:
  /// @throws std::invalid_argument on a bad resolution, FOV, range or rate.
  DepthCamera(const DepthCameraConfig& config, uint64_t seed);
  int64_t period_ns() const { return period_ns_; }
  /// Renders one frame from the vehicle pose in `truth`.
  DepthFrame capture(const Scenario& scenario, const TruthState& truth, int64_t t_ns);
  /// Pose of the camera (sensor frame x = optical axis) for a vehicle pose.
  void sensor_pose(const TruthState& truth, Eigen::Vector3d& position_m,
                   Eigen::Quaterniond& attitude) const;

  /// A pixel whose ray hits within range: row-major pixel index and noise-free depth [m].
  struct PixelDepth {
    int pixel_index{0};
    double depth_m{0.0};
  };
  /// Noise-free depth of every pixel capture() draws noise for (same rays, occlusion and
  /// ground filter; before the noise and the [min, max] depth clip), in pixel order.
  std::vector<PixelDepth> noise_free_depths(const Scenario& scenario, const TruthState& truth);

 private:
  /// Casts every pixel's ray from the sensor pose and calls on_hit(pixel_index, range_m,
  /// direction_world) in pixel order for the rays that hit within range and pass the ground
  /// filter.
  template <typename OnHit>
  void cast_rays(const Scenario& scenario, const Eigen::Vector3d& origin_m,
                 const Eigen::Matrix3d& rotation, OnHit&& on_hit);

  /// Inclusive pixel bounds of the part of the image an obstacle's rays can pass through.
  struct PixelRect {
    int u_min{0};
    int u_max{-1};
    int v_min{0};
    int v_max{-1};
    bool empty() const { return u_min > u_max || v_min > v_max; }
  };
  /// A box the rays of this frame may hit: corners relative to the sensor origin.
  struct FrameBox {
    Eigen::Vector3d min_rel_m;
    Eigen::Vector3d max_rel_m;
    PixelRect pixels;
    double distance_m{0.0};  ///< from the sensor origin (near ones first: earlier ray cut-off)
  };
  /// A cylinder the rays of this frame may hit, with the per-frame terms of its ray test.
  struct FrameCylinder {
    Eigen::Vector2d axis_offset_m;  ///< sensor origin xy minus the axis xy
    double radius_sq_m2{0.0};
    double offset_sq_minus_radius_sq_m2{0.0};  ///< |axis_offset|^2 - r^2 (<= 0: origin over it)
    double z_min_m{0.0};
    double z_max_m{0.0};
    bool contains_origin{false};
    PixelRect pixels;
    double distance_m{0.0};
  };

  /// Pixels whose rays can reach the box [min_rel, max_rel] (relative to the sensor origin,
  /// world axes) at `distance_m` from it, within reach (cull() dropped the others): the
  /// projection of its part between the near and far depth planes, with one pixel of margin;
  /// the whole image when the origin is on the box.
  PixelRect footprint(const Eigen::Vector3d& min_rel_m, const Eigen::Vector3d& max_rel_m,
                      double distance_m, const Eigen::Matrix3d& rotation) const;
  /// Range along the ray (from the sensor origin at height origin_z_m, unit direction dir) to
  /// the cylinder if <= max_range_m (0 when the origin is inside), +inf otherwise.
  static double ray_cylinder_entry(const FrameCylinder& cylinder, double origin_z_m,
                                   const Eigen::Vector3d& dir, double max_range_m);
  /// Fills frame_boxes_, frame_cylinders_ (and near_scene_ when the ground filter needs it).
  void cull(const Scenario& scenario, const Eigen::Vector3d& origin_m,
            const Eigen::Matrix3d& rotation);

  DepthCameraConfig config_;
  int64_t period_ns_;
  DepthNoiseSource noise_;
  std::vector<Eigen::Vector3d> rays_sensor_;  ///< unit directions, sensor frame, row-major
  double focal_u_px_{0.0};
  double focal_v_px_{0.0};
  double min_axis_cos_{1.0};  ///< smallest optical-axis component of a pixel ray
  double max_ray_length_m_{0.0};
  Eigen::Quaterniond mount_attitude_;
  // Per-frame work space (kept to avoid allocations).
  std::vector<FrameBox> frame_boxes_;
  std::vector<FrameCylinder> frame_cylinders_;
  std::vector<const FrameBox*> row_boxes_;
  std::vector<const FrameCylinder*> row_cylinders_;
  Scenario near_scene_;  ///< obstacles within reach, for the ground-return filter
};

}  // namespace hyfcq::vehicle_sim
