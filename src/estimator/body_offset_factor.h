#pragma once
// A GNSS factor evaluated at a point rigidly offset from the IMU (rtk-ins: the antenna).
//
// The inner factor f(y, z_1, ..., z_n) has a 3-vector y in ECEF as its block 0 (the antenna
// position for DD code and phase, the antenna velocity for Doppler). The adapter replaces y by
//   y = x + R_e_w R_w_b o_b
// with x (3, ECEF) the IMU position or velocity of the window state, R_w_b its attitude (body to
// the local ENU frame w of the inertial model, ceres::EigenQuaternionManifold), R_e_w the fixed
// rotation from w to ECEF and o_b a body-frame offset:
//   positions:  o_b = l_b                (the antenna lever arm)
//   velocities: o_b = w_b x l_b          (w_b = bias-corrected gyro rate at the epoch, a constant
//               of the factor; its bias dependence and the Earth rate in w_eb are neglected,
//               < 1e-4 m/s per metre of lever arm)
// Parameter blocks: x (3), q_w_b (4, x y z w), then the inner blocks 1..n unchanged.
// Jacobians: dy/dx = I; the manifold step d turns R_w_b into Exp(2 d) R_w_b (imu_factor.h), so
//   dy/dd = -2 R_e_w [R_w_b o_b]x,
// returned in the 4 ambient columns as J_d (P^T P)^-1 P^T (P = the manifold's PlusJacobian), whose
// product with P is J_d. Use it only with EigenQuaternionManifold on q_w_b.
#include <memory>

#include <Eigen/Core>
#include <ceres/cost_function.h>

namespace canyon::estimator {

class BodyOffsetFactor : public ceres::CostFunction {
 public:
  /// Takes ownership of `inner`.
  BodyOffsetFactor(ceres::CostFunction* inner, const Eigen::Vector3d& offset_b, const Eigen::Matrix3d& R_e_w);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const ceres::CostFunction& inner() const { return *inner_; }
  /// y = x + R_e_w R_w_b o_b for the quaternion q (x y z w).
  Eigen::Vector3d offsetPoint(const double* x, const double* q) const;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  Eigen::Vector3d o_b_;
  Eigen::Matrix3d R_e_w_;
};

}  // namespace canyon::estimator
