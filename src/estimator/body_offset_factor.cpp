#include "estimator/body_offset_factor.h"

#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <ceres/manifold.h>

namespace canyon::estimator {
namespace {
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}
}  // namespace

BodyOffsetFactor::BodyOffsetFactor(ceres::CostFunction* inner, const Eigen::Vector3d& offset_b,
                                   const Eigen::Matrix3d& R_e_w)
    : inner_(inner), o_b_(offset_b), R_e_w_(R_e_w) {
  set_num_residuals(inner_->num_residuals());
  const auto& sizes = inner_->parameter_block_sizes();
  mutable_parameter_block_sizes()->push_back(3);
  mutable_parameter_block_sizes()->push_back(4);
  for (std::size_t i = 1; i < sizes.size(); ++i) mutable_parameter_block_sizes()->push_back(sizes[i]);
}

Eigen::Vector3d BodyOffsetFactor::offsetPoint(const double* x, const double* q) const {
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Quaterniond>(q).normalized().toRotationMatrix();
  return Eigen::Map<const Eigen::Vector3d>(x) + R_e_w_ * (R * o_b_);
}

bool BodyOffsetFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  // Scratch that keeps its capacity across calls: the window evaluates a few hundred of these
  // factors per linearization, and three heap allocations each showed in the profile. One per
  // thread, and never re-entered (the inner factor is a plain GNSS factor).
  thread_local std::vector<const double*> in_params;
  thread_local std::vector<double*> in_jac;
  thread_local std::vector<double> jy;
  const std::size_t n_inner = inner_->parameter_block_sizes().size();
  const Eigen::Vector3d y = offsetPoint(parameters[0], parameters[1]);
  in_params.resize(n_inner);
  in_params[0] = y.data();
  for (std::size_t i = 1; i < n_inner; ++i) in_params[i] = parameters[i + 1];
  const int nr = num_residuals();
  if (!jacobians) return inner_->Evaluate(in_params.data(), residuals, nullptr);

  jy.resize(static_cast<std::size_t>(nr) * 3);
  Eigen::Map<RowMat> J_y(jy.data(), nr, 3);
  in_jac.assign(n_inner, nullptr);
  in_jac[0] = (jacobians[0] || jacobians[1]) ? jy.data() : nullptr;
  for (std::size_t i = 1; i < n_inner; ++i) in_jac[i] = jacobians[i + 1];
  if (!inner_->Evaluate(in_params.data(), residuals, in_jac.data())) return false;
  if (jacobians[0]) Eigen::Map<RowMat>(jacobians[0], nr, 3) = J_y;
  if (jacobians[1]) {
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Quaterniond>(parameters[1]).normalized().toRotationMatrix();
    const Eigen::Matrix3d dy_dd = -2.0 * R_e_w_ * skew(R * o_b_);
    double plus[12];
    ceres::EigenQuaternionManifold().PlusJacobian(parameters[1], plus);
    const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> P(plus);
    const Eigen::Matrix<double, 3, 4> P_pinv = (P.transpose() * P).inverse() * P.transpose();
    Eigen::Map<RowMat>(jacobians[1], nr, 4) = J_y * dy_dd * P_pinv;
  }
  return true;
}

}  // namespace canyon::estimator
