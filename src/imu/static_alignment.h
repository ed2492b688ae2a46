#pragma once
// Coarse static alignment and stationarity detection.
//
// Alignment over a stationary interval (frames: w = ENU, body b as the reader maps it): the
// accelerometer reads f_b = R_b_w (-g_w) = |g| R_b_w e_up, so with R_w_b = Rz(yaw) Ry(pitch) Rx(roll)
// (ZYX Euler angles) and f = mean specific force:
//   roll = atan2(f_y, f_z),   pitch = atan2(-f_x, sqrt(f_y^2 + f_z^2))
// Yaw is not observable from gravity. The gyro reads w_b = b_g + R_b_w Omega_w: the gyro bias is
// the mean rate minus the Earth rate in b. With a latitude, the vertical part Omega sin(lat) e_up
// is removed; the horizontal part (Omega cos(lat), 5e-5 rad/s at 45 deg) needs the yaw, and is
// removed only when a yaw is given, else it stays in the estimate (its bound is reported).
//
// Stationarity: a sample is static when the window of window_s around it has per-axis standard
// deviations of gyro and accel below thresholds, a mean rate below gyro_mean_max (which has
// to allow for the gyro bias) and a mean specific-force norm within gravity_tolerance of g.
// Runs of static samples at least min_duration_s long are returned.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "imu/imu_sample.h"

namespace canyon::imu {

struct AlignmentOptions {
  std::optional<double> latitude;  ///< rad, geodetic; enables Earth-rate removal
  std::optional<double> yaw;       ///< rad, ZYX yaw of R_w_b (from east towards north); full removal
};

struct StaticAlignment {
  double roll = 0.0, pitch = 0.0;                          ///< rad
  Eigen::Matrix3d R_w_b = Eigen::Matrix3d::Identity();     ///< with the given yaw (or 0)
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();     ///< rad/s
  double earth_rate_residual_bound = 0.0;                  ///< rad/s of Earth rate possibly left in gyro_bias
  Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero();    ///< m/s^2
  Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero();     ///< rad/s
  Eigen::Vector3d accel_std = Eigen::Vector3d::Zero();     ///< m/s^2, per axis
  Eigen::Vector3d gyro_std = Eigen::Vector3d::Zero();      ///< rad/s, per axis
  double accel_norm = 0.0;                                 ///< |mean accel|, m/s^2
  std::size_t samples = 0;
};

/// Alignment over samples [begin, end). Returns nullopt if fewer than 2 samples or no gravity.
std::optional<StaticAlignment> alignStatic(const ImuSamples& s, std::size_t begin, std::size_t end,
                                           const AlignmentOptions& opt = {});

struct StationarityOptions {
  double window_s = 1.0;            ///< s, centred window
  double gyro_std_max = 0.005;      ///< rad/s, per axis
  double accel_std_max = 0.05;      ///< m/s^2, per axis
  double gyro_mean_max = 0.05;      ///< rad/s, |mean rate| (bias included)
  double gravity = 9.80665;         ///< m/s^2, expected |f|
  double gravity_tolerance = 0.2;   ///< m/s^2
  double min_duration_s = 1.0;      ///< s, shorter runs are dropped
};

struct StationaryInterval {
  std::size_t begin = 0, end = 0;   ///< sample indices, end exclusive
  int64_t start_ns = 0, end_ns = 0; ///< stamps of the first and last sample
};

std::vector<StationaryInterval> detectStationary(const ImuSamples& s, const StationarityOptions& opt = {});

}  // namespace canyon::imu
