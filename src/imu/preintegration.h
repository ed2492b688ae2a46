#pragma once
// On-manifold IMU preintegration (Forster, Carlone, Dellaert, Scaramuzza, IEEE T-RO 33(1),
// 2017), midpoint rule, with first-order bias correction and a propagated 9x9 covariance.
//
// Between two states i and j the body-frame increments, for the linearisation bias b_lin:
//   dR_{k+1} = dR_k Exp(w_mid dt),               w_mid = (w_k + w_{k+1}) / 2 - b_g
//   a_mid    = (dR_k (f_k - b_a) + dR_{k+1} (f_{k+1} - b_a)) / 2
//   dv_{k+1} = dv_k + a_mid dt,   dp_{k+1} = dp_k + dv_k dt + a_mid dt^2 / 2
// (midpoint in rate, trapezoid in specific force: second order in dt, see mechanization.h).
//
// Errors: the computed increments relate to the error-free ones as dR^ = dR Exp(dtheta),
// dv^ = dv + d_v, dp^ = dp + d_p, and one step is linear in the error of the step's two samples:
//   x_{k+1} = A_k x_k + B_k n_k + C_k n_{k+1},   x = [dtheta, d_v, d_p],  n = [n_g, n_a]
// Each sample's noise enters two steps, so x_k and n_k are correlated; the propagation carries
// S_k = Cov(x_k, n_k) = C_{k-1} Sigma_n:
//   P_{k+1} = A P A^T + B Sigma_n B^T + C Sigma_n C^T + A S B^T + B S^T A^T
// with Sigma_n = diag(sigma_g^2 I, sigma_a^2 I) / dt from the noise densities (white noise of
// density N averaged over a sample interval has variance N^2 / dt). Treating the two samples of
// a step as independent would drop the cross term and give about half the variance; the
// tests check this propagation against Monte Carlo.
//
// Bias Jacobians: a bias change acts like noise -db on every sample, so the 9x6 Jacobian
// J = d[dtheta, dv, dp]/d[b_g, b_a] follows J_{k+1} = A_k J_k - (B_k + C_k), J_0 = 0: the exact
// derivative of the discrete scheme. First-order correction for b = b_lin + db:
//   dR(b) = dR^ Exp(J_R,g db_g),  dv(b) = dv^ + J_v,g db_g + J_v,a db_a,  dp(b) = dp^ + J_p,g db_g + J_p,a db_a
//
// Earth-rotation moments (used by imu_residual.h), integrals over tau in [0, Dt] of the
// rotated specific force a(tau) = dR(tau) (f - b_a):
//   C_v = int tau a(tau) dtau,   C_p = int_0^Dt C_v(tau) dtau
// They are O(Omega Dt) corrections; their bias dependence (O(Omega Dt db)) is neglected.
#include <Eigen/Core>

#include "imu/imu_sample.h"

namespace canyon::imu {

class Preintegration {
 public:
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  using Mat96 = Eigen::Matrix<double, 9, 6>;

  Preintegration(const ImuBias& bias_lin, const ImuNoise& noise);

  /// Integrates the interval [a, b] (b.stamp_ns > a.stamp_ns). Consecutive calls that share a
  /// sample (a of this call == b of the last) carry the noise correlation of that sample.
  void integrate(const ImuSample& a, const ImuSample& b);
  /// Integrates consecutive pairs of samples.
  void integrate(const ImuSamples& samples);

  double dt() const { return dt_; }                          ///< s
  int64_t startNs() const { return t0_ns_; }
  int64_t endNs() const { return t1_ns_; }
  const ImuBias& linearizationBias() const { return bias_lin_; }
  const ImuNoise& noise() const { return noise_; }

  /// Increments at the linearisation bias.
  const Eigen::Matrix3d& deltaR() const { return dR_; }
  const Eigen::Vector3d& deltaV() const { return dv_; }
  const Eigen::Vector3d& deltaP() const { return dp_; }
  /// First-order bias-corrected increments.
  Eigen::Matrix3d deltaR(const ImuBias& b) const;
  Eigen::Vector3d deltaV(const ImuBias& b) const;
  Eigen::Vector3d deltaP(const ImuBias& b) const;

  /// d[dtheta, dv, dp] / d[b_g, b_a] (rows 0-2 rotation, 3-5 velocity, 6-8 position).
  const Mat96& biasJacobian() const { return J_; }
  Eigen::Matrix3d dR_dbg() const { return J_.block<3, 3>(0, 0); }
  Eigen::Matrix3d dV_dbg() const { return J_.block<3, 3>(3, 0); }
  Eigen::Matrix3d dV_dba() const { return J_.block<3, 3>(3, 3); }
  Eigen::Matrix3d dP_dbg() const { return J_.block<3, 3>(6, 0); }
  Eigen::Matrix3d dP_dba() const { return J_.block<3, 3>(6, 3); }

  /// Covariance of [dtheta, dv, dp] from the white noise.
  const Mat9& covariance() const { return P_; }
  /// Covariance of the bias change over dt from the random walks: diag(s_g^2 I, s_a^2 I) dt.
  Eigen::Matrix<double, 6, 6> biasWalkCovariance() const;

  const Eigen::Vector3d& earthMomentV() const { return Cv_; }  ///< C_v, m
  const Eigen::Vector3d& earthMomentP() const { return Cp_; }  ///< C_p, m s

 private:
  ImuBias bias_lin_;
  ImuNoise noise_;
  double dt_ = 0.0;
  int64_t t0_ns_ = 0, t1_ns_ = 0;
  bool started_ = false;
  ImuSample last_b_;                 // last sample integrated, to detect a shared sample
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero(), dp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d Cv_ = Eigen::Vector3d::Zero(), Cp_ = Eigen::Vector3d::Zero();
  Mat96 J_ = Mat96::Zero();
  Mat9 P_ = Mat9::Zero();
  Eigen::Matrix<double, 9, 6> S_ = Eigen::Matrix<double, 9, 6>::Zero();  // Cov(x_k, n_k) of the last sample
};

}  // namespace canyon::imu
