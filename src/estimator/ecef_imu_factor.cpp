#include "estimator/ecef_imu_factor.h"

namespace canyon::estimator {

EcefImuFactor::EcefImuFactor(std::shared_ptr<const imu::Preintegration> pre, const imu::ImuEarth& earth,
                             const Eigen::Vector3d& origin_e, const Eigen::Matrix3d& R_w_e)
    : f_(std::move(pre), earth), o_e_(origin_e), R_w_e_(R_w_e) {}

bool EcefImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  using M153 = Eigen::Matrix<double, 15, 3, Eigen::RowMajor>;
  Eigen::Vector3d pi = R_w_e_ * (Eigen::Map<const Eigen::Vector3d>(parameters[1]) - o_e_);
  Eigen::Vector3d vi = R_w_e_ * Eigen::Map<const Eigen::Vector3d>(parameters[2]);
  Eigen::Vector3d pj = R_w_e_ * (Eigen::Map<const Eigen::Vector3d>(parameters[5]) - o_e_);
  Eigen::Vector3d vj = R_w_e_ * Eigen::Map<const Eigen::Vector3d>(parameters[6]);
  const double* p[8] = {parameters[0], pi.data(), vi.data(), parameters[3],
                        parameters[4], pj.data(), vj.data(), parameters[7]};
  if (!f_.Evaluate(p, residuals, jacobians)) return false;
  if (!jacobians) return true;
  for (int k : {1, 2, 5, 6}) {
    if (!jacobians[k]) continue;
    Eigen::Map<M153> J(jacobians[k]);
    const M153 Jw = J;
    J = Jw * R_w_e_;
  }
  return true;
}

}  // namespace canyon::estimator
