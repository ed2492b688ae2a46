#pragma once
// One IMU sample in the body frame b (= the IMU's measurement axes after any axis mapping of
// the reader, see imu_csv_format.h). Stamps are GPS time in ns (common/time.h).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/calibration.h"

namespace canyon::imu {

struct ImuSample {
  int64_t stamp_ns = 0;                               ///< GPS time, ns since 1980-01-06
  Eigen::Vector3d gyro_b = Eigen::Vector3d::Zero();   ///< angular rate w_ib_b, rad/s
  Eigen::Vector3d accel_b = Eigen::Vector3d::Zero();  ///< specific force f_b, m/s^2
};

using ImuSamples = std::vector<ImuSample>;

/// Gyro and accelerometer biases: true rate = measured - gyro, true force = measured - accel.
struct ImuBias {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< m/s^2
};

/// Linear interpolation of two samples at t_ns (a.stamp_ns <= t_ns <= b.stamp_ns).
ImuSample interpolate(const ImuSample& a, const ImuSample& b, int64_t t_ns);

/// The samples covering [t0_ns, t1_ns], with the first and last replaced by samples
/// interpolated at exactly t0_ns and t1_ns. Empty if the samples do not cover the interval.
ImuSamples sliceImu(const ImuSamples& samples, int64_t t0_ns, int64_t t1_ns);

/// IMU white-noise densities and bias random walks (continuous time), as in calib.yaml.
struct ImuNoise {
  double gyro_noise_density = 1e-4;   ///< rad/s/sqrt(Hz)
  double accel_noise_density = 1e-3;  ///< m/s^2/sqrt(Hz)
  double gyro_random_walk = 1e-5;     ///< rad/s^2/sqrt(Hz)
  double accel_random_walk = 1e-4;    ///< m/s^3/sqrt(Hz)
};

/// The noise figures of a dataset's calib.yaml.
inline ImuNoise noiseFromCalibration(const ImuCalibration& c) {
  return {c.gyro_noise_density, c.accel_noise_density, c.gyro_random_walk, c.accel_random_walk};
}

}  // namespace canyon::imu
