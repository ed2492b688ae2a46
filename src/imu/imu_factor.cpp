#include "imu/imu_factor.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace canyon::imu {
namespace {
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <int N>
void put(double* out, const Eigen::Matrix<double, 15, N>& J) {
  Eigen::Map<Eigen::Matrix<double, 15, N, Eigen::RowMajor>> m(out);
  m = J;
}
}  // namespace

ImuFactor::ImuFactor(std::shared_ptr<const Preintegration> pre, const ImuEarth& earth)
    : pre_(std::move(pre)), earth_(earth) {
  const Eigen::Matrix<double, 15, 15> info = imuResidualCovariance(*pre_).inverse();
  const Eigen::Matrix<double, 15, 15> sym = 0.5 * (info + info.transpose());
  sqrt_info_ = Eigen::LLT<Eigen::Matrix<double, 15, 15>>(sym).matrixL().transpose();
}

ImuState ImuFactor::state(const double* q, const double* p, const double* v, const double* b) {
  ImuState s;
  s.R_w_b = Eigen::Map<const Eigen::Quaterniond>(q).normalized().toRotationMatrix();
  s.p_w = Eigen::Map<const Eigen::Vector3d>(p);
  s.v_w = Eigen::Map<const Eigen::Vector3d>(v);
  s.bias.gyro = Eigen::Map<const Eigen::Vector3d>(b);
  s.bias.accel = Eigen::Map<const Eigen::Vector3d>(b + 3);
  return s;
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const ImuState si = state(parameters[0], parameters[1], parameters[2], parameters[3]);
  const ImuState sj = state(parameters[4], parameters[5], parameters[6], parameters[7]);
  ImuResidualJacobians J;
  const Vector15 r = imuResidual(*pre_, earth_, si, sj, jacobians ? &J : nullptr);
  Eigen::Map<Vector15> res(residuals);
  res = sqrt_info_ * r;
  if (!res.allFinite()) return false;
  if (!jacobians) return true;

  // Right-perturbation rotation Jacobian -> Ceres quaternion ambient Jacobian (see header).
  auto quatJacobian = [&](const double* q, const Mat15x3& J_R, const Eigen::Matrix3d& R, double* out) {
    double plus[12];
    quat_.PlusJacobian(q, plus);
    const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> P(plus);
    const Eigen::Matrix<double, 3, 4> P_pinv = (P.transpose() * P).inverse() * P.transpose();
    const Eigen::Matrix<double, 15, 4> Ja = sqrt_info_ * J_R * (2.0 * R.transpose()) * P_pinv;
    put<4>(out, Ja);
  };
  if (jacobians[0]) quatJacobian(parameters[0], J.R_i, si.R_w_b, jacobians[0]);
  if (jacobians[1]) put<3>(jacobians[1], sqrt_info_ * J.p_i);
  if (jacobians[2]) put<3>(jacobians[2], sqrt_info_ * J.v_i);
  if (jacobians[3]) put<6>(jacobians[3], sqrt_info_ * J.b_i);
  if (jacobians[4]) quatJacobian(parameters[4], J.R_j, sj.R_w_b, jacobians[4]);
  if (jacobians[5]) put<3>(jacobians[5], sqrt_info_ * J.p_j);
  if (jacobians[6]) put<3>(jacobians[6], sqrt_info_ * J.v_j);
  if (jacobians[7]) put<6>(jacobians[7], sqrt_info_ * J.b_j);
  for (int k = 0; k < 8; ++k) {
    if (!jacobians[k]) continue;
    const int n = parameter_block_sizes()[static_cast<std::size_t>(k)];
    if (!Eigen::Map<const RowMat>(jacobians[k], 15, n).allFinite()) return false;
  }
  return true;
}

BiasRandomWalkFactor::BiasRandomWalkFactor(double dt, double gyro_random_walk, double accel_random_walk) {
  const double s = std::sqrt(dt);
  w_ << Eigen::Vector3d::Constant(1.0 / (gyro_random_walk * s)), Eigen::Vector3d::Constant(1.0 / (accel_random_walk * s));
}

bool BiasRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  using V6 = Eigen::Matrix<double, 6, 1>;
  using M6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  const Eigen::Map<const V6> bi(parameters[0]), bj(parameters[1]);
  Eigen::Map<V6> r(residuals);
  r = w_.cwiseProduct(bj - bi);
  const M6 W = w_.asDiagonal();
  if (jacobians) {
    if (jacobians[0]) Eigen::Map<M6>{jacobians[0]} = -W;
    if (jacobians[1]) Eigen::Map<M6>{jacobians[1]} = W;
  }
  return w_.allFinite();
}

}  // namespace canyon::imu
