#pragma once
// Ceres cost functions for IMU preintegration and bias random walk. The model is the pure
// function imuResidual (imu_residual.h, which states the equations and frames); this is the
// thin wrapper that whitens it and maps the Jacobians onto Ceres' parameter blocks.
//
// ImuFactor: residual 15 = L^T r with L L^T = Sigma^-1, Sigma = imuResidualCovariance(pre).
//   Parameter blocks (frames: w = Earth-fixed ENU of earth_model.h, b = IMU body):
//     0 q_w_b,i (4, Eigen order x y z w, ceres::EigenQuaternionManifold)
//     1 p_w,i (3, m)   2 v_w,i (3, m/s)   3 b_i = [b_g (rad/s), b_a (m/s^2)] (6)
//     4 q_w_b,j (4)    5 p_w,j (3)        6 v_w,j (3)                       7 b_j (6)
//   Quaternion blocks: Ceres' EigenQuaternionManifold perturbs on the left with half the
//   rotation vector, q <- [cos|d|, sin|d| d/|d|] * q, i.e. R <- Exp(2 d) R, so the right-perturbation
//   Jacobian J_R of imuResidual becomes J_d = J_R 2 R^T in its tangent space. Ceres wants the
//   Jacobian in the 4-vector and multiplies it by the manifold's PlusJacobian P (4x3); we return
//   J_d (P^T P)^-1 P^T, whose product with P is J_d (the component along the unit-norm
//   constraint is irrelevant on the manifold). Use it only with EigenQuaternionManifold.
//
// BiasRandomWalkFactor: residual 6 = diag(1/(s_g sqrt(dt)), 1/(s_a sqrt(dt))) (b_j - b_i), the
//   same bias term as rows 9-14 of ImuFactor, for state pairs that have no ImuFactor between
//   them (an IMU outage). Parameter blocks: b_i (6), b_j (6). Do not add both for one pair.
#include <memory>

#include <Eigen/Core>
#include <ceres/manifold.h>
#include <ceres/sized_cost_function.h>

#include "imu/imu_residual.h"
#include "imu/preintegration.h"

namespace canyon::imu {

class ImuFactor : public ceres::SizedCostFunction<15, 4, 3, 3, 6, 4, 3, 3, 6> {
 public:
  ImuFactor(std::shared_ptr<const Preintegration> pre, const ImuEarth& earth);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const Eigen::Matrix<double, 15, 15>& sqrtInformation() const { return sqrt_info_; }
  const Preintegration& preintegration() const { return *pre_; }

  /// Unpacks Ceres blocks into an ImuState (quaternion normalised).
  static ImuState state(const double* q, const double* p, const double* v, const double* b);

 private:
  std::shared_ptr<const Preintegration> pre_;
  ImuEarth earth_;
  Eigen::Matrix<double, 15, 15> sqrt_info_;  // L^T
  ceres::EigenQuaternionManifold quat_;
};

class BiasRandomWalkFactor : public ceres::SizedCostFunction<6, 6, 6> {
 public:
  /// dt in s; random walks in rad/s^2/sqrt(Hz) and m/s^3/sqrt(Hz).
  BiasRandomWalkFactor(double dt, double gyro_random_walk, double accel_random_walk);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Matrix<double, 6, 1> w_;
};

}  // namespace canyon::imu
