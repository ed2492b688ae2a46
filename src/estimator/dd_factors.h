#pragma once
// Double-differenced GNSS code and carrier-phase factors between a rover and a base of known
// position, for one group of satellites (one system and frequency band) at one epoch.
//
// Frames: ECEF. Parameter blocks: p_e (rover antenna position, 3) and, for phase, one
// single-difference ambiguity N_sd = N_rover - N_base per satellite (1 each, cycles), the
// reference satellite's first.
//
// For satellite i and reference j, with rho_x^i the Sagnac-corrected geometric range from
// receiver x to satellite i (satellite position at that receiver's transmission time):
//   code:  P_dd^ij = (rho_r^i - rho_b^i) - (rho_r^j - rho_b^j) + T_dd^ij + e
//   phase: lambda_i Phi_sd^i - lambda_j Phi_sd^j
//            = (rho_r^i - rho_b^i) - (rho_r^j - rho_b^j) + T_dd^ij + lambda_i N_sd^i - lambda_j N_sd^j + e
// (lambda_i = lambda_j except for GLONASS FDMA). Receiver clocks cancel in the double difference;
// T_dd is the modelled troposphere difference (the caller folds it into the observation).
// The n-1 double differences of a group share the reference and so are correlated:
//   C = D diag(sigma_sd^2) D^T,  D = [-1 | I]  ->  C = sigma_j^2 1 1^T + diag(sigma_i^2).
// Residuals are whitened with W = L^-1, C = L L^T, so the factor's cost is r^T C^-1 r.
//
// rho = |s - p| + (omega_e / c)(s_x p_y - s_y p_x);  d rho / d p = -u^T + (omega_e / c) [-s_y, s_x, 0],, u^i = (s^i - p) / |s^i - p|.
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

namespace canyon::estimator {

/// One satellite of a double-difference group. The first element of a group is the reference.
struct DdSatellite {
  Eigen::Vector3d sat_pos_rover = Eigen::Vector3d::Zero();  ///< ECEF at rover transmission, m
  double base_range_m = 0.0;     ///< Sagnac-corrected range base -> satellite, m
  double sd_obs_m = 0.0;         ///< single difference rover - base (code m, or lambda*phase m), minus SD troposphere model
  double sd_sigma_m = 1.0;       ///< standard deviation of the single difference, m
  double wavelength_m = 0.0;     ///< phase only
};

/// Sagnac-corrected range and its gradient with respect to the receiver position.
double sagnacRange(const Eigen::Vector3d& sat, const Eigen::Vector3d& rx, Eigen::Vector3d* d_rx = nullptr);

/// Whitening matrix W (lower triangular) of the n-1 double differences of a group.
Eigen::MatrixXd ddWhitening(const std::vector<DdSatellite>& group);

/// DD code: residual blocks (n-1), parameter p_e (3).
class DdCodeFactor : public ceres::CostFunction {
 public:
  explicit DdCodeFactor(std::vector<DdSatellite> group);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Unwhitened residuals at p (for outlier tests), m.
  Eigen::VectorXd rawResiduals(const Eigen::Vector3d& p) const;
  const std::vector<DdSatellite>& group() const { return group_; }

 private:
  std::vector<DdSatellite> group_;
  Eigen::MatrixXd W_;
};

/// DD phase: n-1 residuals, parameters p_e (3), N_sd of the reference, N_sd of each other satellite.
class DdPhaseFactor : public ceres::CostFunction {
 public:
  explicit DdPhaseFactor(std::vector<DdSatellite> group);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Unwhitened residuals, m, at p with SD ambiguities n (cycles, reference first).
  Eigen::VectorXd rawResiduals(const Eigen::Vector3d& p, const Eigen::VectorXd& n) const;
  const std::vector<DdSatellite>& group() const { return group_; }

 private:
  std::vector<DdSatellite> group_;
  Eigen::MatrixXd W_;
};

}  // namespace canyon::estimator
