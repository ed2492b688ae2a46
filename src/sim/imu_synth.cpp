#include "sim/imu_synth.h"

#include <cmath>

namespace canyon::sim {

void idealImu(const BodyState& x, const imu::LocalLevelFrame& frame, Eigen::Vector3d& w_ib_b, Eigen::Vector3d& f_b) {
  const Eigen::Matrix3d R_b_w = x.R_w_b.transpose();
  const Eigen::Vector3d& omega = frame.omegaIe();
  f_b = R_b_w * (x.a_w_b - frame.gravity(x.p_w_b) + 2.0 * omega.cross(x.v_w_b));
  w_ib_b = x.w_wb_b + R_b_w * omega;
}

ImuErrorModel::ImuErrorModel(const ImuSpec& spec, uint64_t seed)
    : spec_(spec), rng_(deriveSeed(seed, "imu")), dt_(1.0 / spec.rate_hz) {
  if (!spec_.errors) return;
  // Fixed order of draws: the run's numbers depend only on the seed.
  for (int k = 0; k < 3; ++k) state_.gyro_bias[k] = rng_.normal(spec_.gyro_turn_on_bias);
  for (int k = 0; k < 3; ++k) state_.accel_bias[k] = rng_.normal(spec_.accel_turn_on_bias);
  for (int k = 0; k < 3; ++k) state_.gyro_scale[k] = rng_.normal(spec_.gyro_scale_factor_ppm * 1e-6);
  for (int k = 0; k < 3; ++k) state_.accel_scale[k] = rng_.normal(spec_.accel_scale_factor_ppm * 1e-6);
}

void ImuErrorModel::apply(const Eigen::Vector3d& w, const Eigen::Vector3d& f, Eigen::Vector3d& w_meas,
                          Eigen::Vector3d& f_meas) {
  if (!spec_.errors) {
    w_meas = w, f_meas = f;
    return;
  }
  const double sw = spec_.gyro_noise_density / std::sqrt(dt_), sf = spec_.accel_noise_density / std::sqrt(dt_);
  const double rw = spec_.gyro_random_walk * std::sqrt(dt_), rf = spec_.accel_random_walk * std::sqrt(dt_);
  for (int k = 0; k < 3; ++k) {
    w_meas[k] = (1.0 + state_.gyro_scale[k]) * w[k] + state_.gyro_bias[k] + rng_.normal(sw);
    f_meas[k] = (1.0 + state_.accel_scale[k]) * f[k] + state_.accel_bias[k] + rng_.normal(sf);
  }
  for (int k = 0; k < 3; ++k) {
    state_.gyro_bias[k] += rng_.normal(rw);
    state_.accel_bias[k] += rng_.normal(rf);
  }
}

std::vector<ImuSample> synthesizeImu(const VehicleTrajectory& traj, const imu::LocalLevelFrame& frame,
                                     const ImuSpec& spec, uint64_t seed, GpsTime start, double duration_s) {
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / spec.rate_hz));
  const auto n = static_cast<std::size_t>(std::llround(duration_s * spec.rate_hz));
  ImuErrorModel errors(spec, seed);
  std::vector<ImuSample> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int64_t dt_ns = static_cast<int64_t>(k) * period_ns;
    Eigen::Vector3d w, f;
    idealImu(traj.at(static_cast<double>(dt_ns) * 1e-9), frame, w, f);
    out[k].stamp_ns = start.ns + dt_ns;
    errors.apply(w, f, out[k].gyro_b, out[k].accel_b);
  }
  return out;
}

ImuCalibration imuCalibration(const ImuSpec& spec) {
  ImuCalibration c;
  c.rate_hz = spec.rate_hz;
  c.gyro_noise_density = spec.gyro_noise_density;
  c.gyro_random_walk = spec.gyro_random_walk;
  c.accel_noise_density = spec.accel_noise_density;
  c.accel_random_walk = spec.accel_random_walk;
  return c;
}

}  // namespace canyon::sim
