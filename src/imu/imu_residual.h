#pragma once
// The IMU preintegration residual between states i and j, a pure function with optional
// analytic Jacobians (wrapped for Ceres by imu_factor.h).
//
// Frames: w is the Earth-fixed local-level ENU frame of earth_model.h; states hold R_w_b,
// p_w, v_w of the IMU and the biases b = [b_g, b_a]. In w the Earth turns the body at the
// constant rate Omega = omega_ie_w, and v obeys dv/dt = R f + g - 2 Omega x v (mechanization.h).
// Integrating that model from t_i to t_j = t_i + Dt gives, with the preintegrated increments
// dR, dv, dp (bias-corrected to b_i, preintegration.h), A = Exp(Omega Dt), w_i = R_i^T Omega:
//   R_j = A^T R_i dR                                             (exact: Omega is constant)
//   R_i dv = v_j - v_i - g Dt + 2 Omega x (p_j - p_i) + Omega x R_i C_v
//   R_i dp = p_j - p_i - v_i Dt - g Dt^2/2 + Omega x (2 v_i + v_j) Dt^2/3 + Omega x R_i C_p
// The Coriolis term in v is exact (int v dt = p_j - p_i); in p it takes int (p - p_i) dt as
// Dt^2 (2 v_i + v_j) / 6 (constant acceleration). The C terms are the first-order effect of the
// Earth turning the specific force, Exp(-Omega tau) ~= I - [Omega]x tau. g is one vector for
// the interval (evaluate it at the middle of the interval: the gradient of gravity along the
// way then cancels to first order).
//
// Residual (15): r = [r_R, r_v, r_p, r_bg, r_ba],
//   r_R = Log(dR(b_i)^T R_i^T A R_j)
//   r_v = R_i^T X_v + w_i x C_v - dv(b_i),   X_v = v_j - v_i - g Dt + 2 Omega x (p_j - p_i)
//   r_p = R_i^T X_p + w_i x C_p - dp(b_i),   X_p = p_j - p_i - v_i Dt - g Dt^2/2 + Omega x (2 v_i + v_j) Dt^2/3
//   r_b = b_j - b_i
// Jacobians are with respect to a right perturbation of the rotations, R <- R Exp(dtheta), and
// additive ones of p, v, b; rows follow r, columns the 3 (or 6 for b) tangent coordinates.
#include <Eigen/Core>

#include "imu/imu_sample.h"
#include "imu/preintegration.h"

namespace canyon::imu {

struct ImuState {
  Eigen::Matrix3d R_w_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< m/s
  ImuBias bias;
};

using Vector15 = Eigen::Matrix<double, 15, 1>;
using Mat15x3 = Eigen::Matrix<double, 15, 3>;
using Mat15x6 = Eigen::Matrix<double, 15, 6>;

struct ImuResidualJacobians {
  Mat15x3 R_i, p_i, v_i;  ///< d r / d(theta_i, p_i, v_i)
  Mat15x6 b_i;            ///< d r / d(b_g,i, b_a,i)
  Mat15x3 R_j, p_j, v_j;
  Mat15x6 b_j;
};

/// The Earth quantities of the interval, in w.
struct ImuEarth {
  Eigen::Vector3d gravity_w = Eigen::Vector3d(0.0, 0.0, -9.80665);  ///< m/s^2
  Eigen::Vector3d omega_ie_w = Eigen::Vector3d::Zero();            ///< rad/s
};

Vector15 imuResidual(const Preintegration& pre, const ImuEarth& earth, const ImuState& i, const ImuState& j,
                     ImuResidualJacobians* jac = nullptr);

/// 15x15 covariance of the raw residual: blockdiag(pre.covariance(), pre.biasWalkCovariance()).
Eigen::Matrix<double, 15, 15> imuResidualCovariance(const Preintegration& pre);

}  // namespace canyon::imu
