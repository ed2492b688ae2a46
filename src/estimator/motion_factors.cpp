#include "estimator/motion_factors.h"

#include <cmath>

#include <Eigen/Geometry>
#include <ceres/manifold.h>

#include "imu/so3.h"

namespace canyon::estimator {
namespace {
using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
}

ConstantVelocityFactor::ConstantVelocityFactor(double dt, double qh, double qv, const Eigen::Matrix3d& R)
    : dt_(dt) {
  const double sp_h = std::sqrt(qh * dt * dt * dt / 12.0), sp_v = std::sqrt(qv * dt * dt * dt / 12.0);
  const double sv_h = std::sqrt(qh * dt), sv_v = std::sqrt(qv * dt);
  Wp_ = Eigen::Vector3d(1.0 / sp_h, 1.0 / sp_h, 1.0 / sp_v).asDiagonal() * R;
  Wv_ = Eigen::Vector3d(1.0 / sv_h, 1.0 / sv_h, 1.0 / sv_v).asDiagonal() * R;
}

bool ConstantVelocityFactor::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p0(x[0]), v0(x[1]), p1(x[2]), v1(x[3]);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
  r.head<3>() = Wp_ * (p1 - p0 - 0.5 * dt_ * (v0 + v1));
  r.tail<3>() = Wv_ * (v1 - v0);
  if (!jacobians) return true;
  auto set = [&](int i, const Eigen::Matrix3d& top, const Eigen::Matrix3d& bottom) {
    if (!jacobians[i]) return;
    Eigen::Map<Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> J(jacobians[i]);
    J.topRows<3>() = top;
    J.bottomRows<3>() = bottom;
  };
  const Eigen::Matrix3d Z = Eigen::Matrix3d::Zero();
  set(0, -Wp_, Z);
  set(1, -0.5 * dt_ * Wp_, -Wv_);
  set(2, Wp_, Z);
  set(3, -0.5 * dt_ * Wp_, Wv_);
  return true;
}

ClockDriftFactor::ClockDriftFactor(double dt, double sigma) : w_(1.0 / (sigma * std::sqrt(std::max(dt, 1e-3)))) {}

bool ClockDriftFactor::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  residuals[0] = w_ * (x[1][0] - x[0][0]);
  if (jacobians) {
    if (jacobians[0]) jacobians[0][0] = -w_;
    if (jacobians[1]) jacobians[1][0] = w_;
  }
  return true;
}

DopplerFactor::DopplerFactor(const Eigen::Vector3d& u, const Eigen::Vector3d& vs, double sat_drift, double obs,
                             double sigma)
    : u_(u), vs_(vs), sat_drift_(sat_drift), obs_(obs), w_(1.0 / sigma) {}

bool DopplerFactor::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> v(x[0]);
  residuals[0] = w_ * (u_.dot(vs_ - v) + x[1][0] - sat_drift_ - obs_);
  if (jacobians) {
    if (jacobians[0]) {
      Eigen::Map<Eigen::Vector3d> J(jacobians[0]);
      J = -w_ * u_;
    }
    if (jacobians[1]) jacobians[1][0] = w_;
  }
  return true;
}

bool ZeroVelocityFactor::Evaluate(double const* const* x, double* r, double** j) const {
  for (int i = 0; i < 3; ++i) r[i] = w_ * x[0][i];
  if (j && j[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(j[0]);
    J = w_ * Eigen::Matrix3d::Identity();
  }
  return true;
}

NonHolonomicFactor::NonHolonomicFactor(const Eigen::Matrix3d& R_w_e, double sigma_lateral_mps,
                                       double sigma_vertical_mps)
    : R_w_e_(R_w_e), w_(1.0 / sigma_lateral_mps, 1.0 / sigma_vertical_mps) {}

bool NonHolonomicFactor::Evaluate(double const* const* x, double* r, double** j) const {
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Quaterniond>(x[0]).normalized().toRotationMatrix();
  const Eigen::Vector3d v_w = R_w_e_ * Eigen::Map<const Eigen::Vector3d>(x[1]);
  const Eigen::Vector3d v_b = R.transpose() * v_w;
  r[0] = w_(0) * v_b.y();
  r[1] = w_(1) * v_b.z();
  if (!j) return true;
  // Rows y and z of R^T, weighted.
  const Eigen::Matrix<double, 2, 3> S = w_.asDiagonal() * R.transpose().bottomRows<2>();
  if (j[0]) {
    double plus[12];
    ceres::EigenQuaternionManifold().PlusJacobian(x[0], plus);
    const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> P(plus);
    const Eigen::Matrix<double, 3, 4> P_pinv = (P.transpose() * P).inverse() * P.transpose();
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> J_q(j[0]);
    J_q = 2.0 * S * imu::skew(v_w) * P_pinv;
  }
  if (j[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J_v(j[1]);
    J_v = S * R_w_e_;
  }
  return true;
}

}  // namespace canyon::estimator
