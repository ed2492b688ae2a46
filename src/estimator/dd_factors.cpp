#include "estimator/dd_factors.h"

#include <Eigen/Cholesky>

#include "common/geodesy.h"

namespace canyon::estimator {
namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// d(rho^i - rho^ref)/dp for every non-reference satellite: shared by code and phase.
RowMajor ddPositionJacobian(const std::vector<DdSatellite>& group, const Eigen::Vector3d& p) {
  const int n = static_cast<int>(group.size()) - 1;
  Eigen::Vector3d g_ref;
  sagnacRange(group[0].sat_pos_rover, p, &g_ref);
  RowMajor J(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d g;
    sagnacRange(group[static_cast<std::size_t>(i + 1)].sat_pos_rover, p, &g);
    J.row(i) = (g - g_ref).transpose();
  }
  return J;
}
}  // namespace

double sagnacRange(const Eigen::Vector3d& s, const Eigen::Vector3d& p, Eigen::Vector3d* d_rx) {
  const Eigen::Vector3d d = s - p;
  const double r = d.norm();
  constexpr double k = kOmegaEarth / kSpeedOfLight;
  if (d_rx) *d_rx = -d / r + k * Eigen::Vector3d(-s.y(), s.x(), 0.0);
  return r + k * (s.x() * p.y() - s.y() * p.x());
}

Eigen::MatrixXd ddWhitening(const std::vector<DdSatellite>& g) {
  const int n = static_cast<int>(g.size()) - 1;
  const double vj = g[0].sd_sigma_m * g[0].sd_sigma_m;
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(n, n, vj);
  for (int i = 0; i < n; ++i) C(i, i) += g[static_cast<std::size_t>(i + 1)].sd_sigma_m * g[static_cast<std::size_t>(i + 1)].sd_sigma_m;
  const Eigen::MatrixXd L = C.llt().matrixL();
  return L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
}

DdCodeFactor::DdCodeFactor(std::vector<DdSatellite> group) : group_(std::move(group)), W_(ddWhitening(group_)) {
  set_num_residuals(static_cast<int>(group_.size()) - 1);
  mutable_parameter_block_sizes()->push_back(3);
}

Eigen::VectorXd DdCodeFactor::rawResiduals(const Eigen::Vector3d& p) const {
  const int n = num_residuals();
  Eigen::VectorXd r(n);
  const DdSatellite& ref = group_[0];
  const double sd_ref = sagnacRange(ref.sat_pos_rover, p) - ref.base_range_m;
  for (int i = 0; i < n; ++i) {
    const DdSatellite& s = group_[static_cast<std::size_t>(i + 1)];
    const double sd = sagnacRange(s.sat_pos_rover, p) - s.base_range_m;
    r(i) = (sd - sd_ref) - (s.sd_obs_m - ref.sd_obs_m);
  }
  return r;
}

bool DdCodeFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p(parameters[0]);
  const int n = num_residuals();
  Eigen::Map<Eigen::VectorXd>(residuals, n) = W_ * rawResiduals(p);
  if (jacobians && jacobians[0]) {
    Eigen::Map<RowMajor>(jacobians[0], n, 3) = W_ * ddPositionJacobian(group_, p);
  }
  return true;
}

DdPhaseFactor::DdPhaseFactor(std::vector<DdSatellite> group) : group_(std::move(group)), W_(ddWhitening(group_)) {
  set_num_residuals(static_cast<int>(group_.size()) - 1);
  mutable_parameter_block_sizes()->push_back(3);
  for (std::size_t i = 0; i < group_.size(); ++i) mutable_parameter_block_sizes()->push_back(1);
}

Eigen::VectorXd DdPhaseFactor::rawResiduals(const Eigen::Vector3d& p, const Eigen::VectorXd& amb) const {
  const int n = num_residuals();
  Eigen::VectorXd r(n);
  const DdSatellite& ref = group_[0];
  const double sd_ref = sagnacRange(ref.sat_pos_rover, p) - ref.base_range_m + ref.wavelength_m * amb(0);
  for (int i = 0; i < n; ++i) {
    const DdSatellite& s = group_[static_cast<std::size_t>(i + 1)];
    const double sd = sagnacRange(s.sat_pos_rover, p) - s.base_range_m + s.wavelength_m * amb(i + 1);
    r(i) = (sd - sd_ref) - (s.sd_obs_m - ref.sd_obs_m);
  }
  return r;
}

bool DdPhaseFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p(parameters[0]);
  const int n = num_residuals();
  Eigen::VectorXd amb(n + 1);
  for (int i = 0; i <= n; ++i) amb(i) = parameters[i + 1][0];
  Eigen::Map<Eigen::VectorXd>(residuals, n) = W_ * rawResiduals(p, amb);
  if (!jacobians) return true;
  if (jacobians[0]) {
    Eigen::Map<RowMajor>(jacobians[0], n, 3) = W_ * ddPositionJacobian(group_, p);
  }
  // d r / d N_ref = -lambda_ref for every row; d r_i / d N_i = lambda_i.
  if (jacobians[1]) Eigen::Map<Eigen::VectorXd>(jacobians[1], n) = W_ * Eigen::VectorXd::Constant(n, -group_[0].wavelength_m);
  for (int i = 0; i < n; ++i) {
    if (!jacobians[i + 2]) continue;
    Eigen::Map<Eigen::VectorXd>(jacobians[i + 2], n) = W_.col(i) * group_[static_cast<std::size_t>(i + 1)].wavelength_m;
  }
  return true;
}

}  // namespace canyon::estimator
