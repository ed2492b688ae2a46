#pragma once
// Motion-model and Doppler factors of the GNSS window.
//
// ConstantVelocityFactor — white-noise acceleration between consecutive states k-1, k (dt apart):
//   r_p = p_k - p_{k-1} - dt/2 (v_{k-1} + v_k),   Cov(r_p) = q dt^3 / 12
//   r_v = v_k - v_{k-1},                          Cov(r_v) = q dt
//   (the trapezoidal form makes r_p and r_v uncorrelated). q is a spectral density in m^2/s^3,
//   separate for the horizontal and vertical axes of a fixed local ENU frame R_enu_ecef.
//   Parameter blocks: p_{k-1} (3), v_{k-1} (3), p_k (3), v_k (3), ECEF.
//
// ClockDriftFactor — random walk of the receiver clock drift d (m/s): r = (d_k - d_{k-1}) / (s sqrt(dt)).
//
// ZeroVelocityFactor — zero-velocity update of a state the IMU and the window's own prediction
//   both call stationary: r = v / sigma (3), v ECEF. Parameter block: v (3).
//
// NonHolonomicFactor — a wheeled vehicle neither slides sideways nor leaves the road surface: the
//   velocity of the IMU (body origin, assumed on the vehicle's axis of no side slip) has no
//   component along the body's y (left) and z (up) axes,
//     r = diag(1/sigma_y, 1/sigma_z) [e_y e_z]^T R_w_b^T R_w_e v_e,
//   v_e ECEF, R_w_b the attitude (body -> local ENU w of the inertial model, quaternion x y z w on
//   ceres::EigenQuaternionManifold), R_w_e the fixed rotation ECEF -> w. The manifold step d turns
//   R_w_b into Exp(2 d) R_w_b, so d v_b / d d = 2 R_w_b^T [v_w]x, returned in the 4 ambient
//   columns through the pseudo-inverse of the manifold's PlusJacobian (as body_offset_factor.h).
//   Parameter blocks: q_w_b (4), v_e (3).
//
// DopplerFactor — undifferenced Doppler of one satellite at the rover, frames ECEF:
//   -lambda D = u^T (v_s - v) + d - c ddt_s + e,   u = (s - p) / |s - p|,  e ~ N(0, sigma^2)
//   Parameter blocks: v (3), d (1). The line of sight u is fixed at construction (from the
//   a-priori position), since 1 m of position error changes it by ~5e-8 rad.
#include <Eigen/Core>
#include <ceres/sized_cost_function.h>

namespace canyon::estimator {

class ConstantVelocityFactor : public ceres::SizedCostFunction<6, 3, 3, 3, 3> {
 public:
  ConstantVelocityFactor(double dt, double q_horizontal, double q_vertical, const Eigen::Matrix3d& R_enu_ecef);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double dt_;
  Eigen::Matrix3d Wp_, Wv_;  // whitening: diag(1/sigma) R_enu_ecef
};

class ClockDriftFactor : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  ClockDriftFactor(double dt, double sigma_mps_per_sqrt_s);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double w_;
};

class ZeroVelocityFactor : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit ZeroVelocityFactor(double sigma_mps) : w_(1.0 / sigma_mps) {}
  bool Evaluate(double const* const* x, double* r, double** j) const override;

 private:
  double w_;
};

class NonHolonomicFactor : public ceres::SizedCostFunction<2, 4, 3> {
 public:
  NonHolonomicFactor(const Eigen::Matrix3d& R_w_e, double sigma_lateral_mps, double sigma_vertical_mps);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Matrix3d R_w_e_;
  Eigen::Vector2d w_;
};

class DopplerFactor : public ceres::SizedCostFunction<1, 3, 1> {
 public:
  /// range_rate_obs = -lambda * D (m/s); sat_clock_drift_mps = c * ddt_s.
  DopplerFactor(const Eigen::Vector3d& line_of_sight, const Eigen::Vector3d& sat_vel, double sat_clock_drift_mps,
                double range_rate_obs, double sigma_mps);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector3d u_, vs_;
  double sat_drift_, obs_, w_;
};

}  // namespace canyon::estimator
