#pragma once
// Small SO(3) toolkit for the IMU module (Forster et al. 2017, "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", IEEE T-RO 33(1), sec. III and appendix).
//   Exp(phi) : rotation vector -> rotation matrix (Rodrigues)
//   Log(R)   : inverse of Exp on angles in [0, pi)
//   Jr(phi)  : right Jacobian, Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d)
//   Jr^-1    : its inverse,     Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d
// Small-angle branches use Taylor series, so all functions are smooth through zero.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace canyon::imu {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew(phi);
  double a, b;  // R = I + a K + b K^2
  if (t2 < 1e-10) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  // Through the quaternion: stable near 0 and near pi.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (n < 1e-10) return 2.0 * q.vec() / q.w();
  return 2.0 * std::atan2(n, q.w()) / n * q.vec();
}

inline Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew(phi);
  double a, b;  // Jr = I - a K + b K^2
  if (t2 < 1e-10) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() - a * K + b * K * K;
}

inline Eigen::Matrix3d rightJacobianInvSO3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew(phi);
  double b;  // Jr^-1 = I + K/2 + b K^2
  if (t2 < 1e-10) {
    b = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    b = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * K + b * K * K;
}

}  // namespace canyon::imu
