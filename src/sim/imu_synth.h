#pragma once
// IMU measurements from the trajectory: what an IMU strapped to the body frame b would read.
//
// Ideal signals. The world frame w (ENU at the origin) is fixed to the Earth, so it rotates with
// Omega = omega_ie_w (constant in w) against inertial space. For a body at r (from the Earth's
// centre) with velocity v = dr/dt|_w and acceleration a = d2r/dt2|_w, the inertial acceleration
// is a + 2 Omega x v + Omega x (Omega x r) and equals f + G (specific force plus gravitation).
// With gravity g = G - Omega x (Omega x r) (imu/earth_model.h):
//   f_b    = R_b_w (a_w - g_w(p) + 2 Omega_w x v_w)
//   w_ib_b = w_wb_b + R_b_w Omega_w
// This is the usual navigation-frame form f_b = R_b_n (a_n - g_n + (2 omega_ie + omega_en) x v_n)
// with w_ib_b = w_nb_b + R_b_n (omega_ie_n + omega_en_n), written in the Earth-fixed frame: the
// transport rate omega_en vanishes (w does not turn against the Earth), a_w = a_n + omega_en x v_n,
// w_wb = omega_en + w_nb, and the turning of the local vertical along the way is in g_w(p).
//
// Error model, per axis and sensor, sample interval dt = 1 / rate:
//   y_k = (1 + s) x_k + b_k + n_k,   n_k ~ N(0, N^2 / dt)        white noise, density N
//   b_0 ~ N(0, sigma_b0^2),          b_{k+1} = b_k + K sqrt(dt) w_k, w_k ~ N(0, 1)   bias random walk K
//   s ~ N(0, (ppm 1e-6)^2)                                       scale factor, fixed per run
// drawn from a std::mt19937_64 seeded from the run seed: the same seed gives the same numbers.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/calibration.h"
#include "common/time.h"
#include "imu/earth_model.h"
#include "sim/random.h"
#include "sim/scenario.h"
#include "sim/trajectory.h"

namespace canyon::sim {

struct ImuSample {
  int64_t stamp_ns = 0;                               ///< GPS time
  Eigen::Vector3d gyro_b = Eigen::Vector3d::Zero();   ///< rad/s
  Eigen::Vector3d accel_b = Eigen::Vector3d::Zero();  ///< m/s^2, specific force
};

/// Error-free angular rate w_ib_b and specific force f_b of a body state.
void idealImu(const BodyState& x, const imu::LocalLevelFrame& frame, Eigen::Vector3d& w_ib_b, Eigen::Vector3d& f_b);

/// The realised error parameters of a run (truth for checking bias estimates).
struct ImuErrorState {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();    ///< rad/s, current
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   ///< m/s^2, current
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();   ///< dimensionless (ppm 1e-6)
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
};

/// Applies the error model sample by sample.
class ImuErrorModel {
 public:
  ImuErrorModel(const ImuSpec& spec, uint64_t seed);
  /// Measurement of the true (w, f); advances the bias random walks by one sample.
  void apply(const Eigen::Vector3d& w_true, const Eigen::Vector3d& f_true, Eigen::Vector3d& w_meas,
             Eigen::Vector3d& f_meas);
  const ImuErrorState& state() const { return state_; }

 private:
  ImuSpec spec_;
  Rng rng_;
  double dt_;
  ImuErrorState state_;
};

/// Samples at start + k / rate for k = 0 .. round(duration * rate) - 1.
std::vector<ImuSample> synthesizeImu(const VehicleTrajectory& traj, const imu::LocalLevelFrame& frame,
                                     const ImuSpec& spec, uint64_t seed, GpsTime start, double duration_s);

/// The noise figures of a grade as calib.yaml holds them.
ImuCalibration imuCalibration(const ImuSpec& spec);

}  // namespace canyon::sim
