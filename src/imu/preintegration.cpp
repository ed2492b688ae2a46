#include "imu/preintegration.h"

#include "imu/so3.h"

namespace canyon::imu {

Preintegration::Preintegration(const ImuBias& bias_lin, const ImuNoise& noise) : bias_lin_(bias_lin), noise_(noise) {}

void Preintegration::integrate(const ImuSample& a, const ImuSample& b) {
  const double dt = static_cast<double>(b.stamp_ns - a.stamp_ns) * 1e-9;
  if (!(dt > 0.0)) return;
  const bool shared = started_ && a.stamp_ns == last_b_.stamp_ns && a.gyro_b == last_b_.gyro_b &&
                      a.accel_b == last_b_.accel_b;
  if (!started_) t0_ns_ = a.stamp_ns;
  started_ = true;
  t1_ns_ = b.stamp_ns;
  last_b_ = b;

  const Eigen::Vector3d w_mid = 0.5 * (a.gyro_b + b.gyro_b) - bias_lin_.gyro;
  const Eigen::Vector3d fa = a.accel_b - bias_lin_.accel, fb = b.accel_b - bias_lin_.accel;
  const Eigen::Matrix3d E = expSO3(w_mid * dt);
  const Eigen::Matrix3d Jr = rightJacobianSO3(w_mid * dt);
  const Eigen::Matrix3d Ra = dR_, Rb = dR_ * E;
  const Eigen::Vector3d a_mid = 0.5 * (Ra * fa + Rb * fb);

  // Linearised step (see the header): x_{k+1} = A x_k + B n_k + C n_{k+1}.
  const Eigen::Matrix3d Ma = Ra * skew(fa), Mb = Rb * skew(fb);
  const Eigen::Matrix3d da_dth = -0.5 * (Ma + Mb * E.transpose());
  const Eigen::Matrix3d da_dng = -0.25 * Mb * Jr * dt;  // for n_g of either sample
  const double dt2 = dt * dt;
  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 0) = E.transpose();
  A.block<3, 3>(3, 0) = da_dth * dt;
  A.block<3, 3>(6, 0) = 0.5 * da_dth * dt2;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Mat96 B = Mat96::Zero(), C = Mat96::Zero();
  B.block<3, 3>(0, 0) = 0.5 * Jr * dt;
  B.block<3, 3>(3, 0) = da_dng * dt;
  B.block<3, 3>(6, 0) = 0.5 * da_dng * dt2;
  C.topLeftCorner<9, 3>() = B.topLeftCorner<9, 3>();
  B.block<3, 3>(3, 3) = 0.5 * Ra * dt;
  B.block<3, 3>(6, 3) = 0.25 * Ra * dt2;
  C.block<3, 3>(3, 3) = 0.5 * Rb * dt;
  C.block<3, 3>(6, 3) = 0.25 * Rb * dt2;

  Eigen::Matrix<double, 6, 1> sn;
  sn << Eigen::Vector3d::Constant(noise_.gyro_noise_density * noise_.gyro_noise_density / dt),
      Eigen::Vector3d::Constant(noise_.accel_noise_density * noise_.accel_noise_density / dt);
  const auto Sn = sn.asDiagonal();
  // S_ holds Cov(x_k, n_k) of the shared sample a (zero if a is a fresh sample).
  const Eigen::Matrix<double, 9, 6> S = shared ? S_ : Eigen::Matrix<double, 9, 6>::Zero();
  const Mat9 cross = A * S * B.transpose();
  P_ = A * P_ * A.transpose() + B * Sn * B.transpose() + C * Sn * C.transpose() + cross + cross.transpose();
  S_ = C * Sn;
  J_ = A * J_ - (B + C);

  // Earth-rotation moments at the step's mid-time tau_m.
  const double tau_m = dt_ + 0.5 * dt;
  Cp_ += Cv_ * dt + 0.5 * a_mid * tau_m * dt2;
  Cv_ += a_mid * tau_m * dt;

  dp_ += dv_ * dt + 0.5 * a_mid * dt2;
  dv_ += a_mid * dt;
  dR_ = Rb;
  dt_ += dt;
}

void Preintegration::integrate(const ImuSamples& samples) {
  for (std::size_t k = 1; k < samples.size(); ++k) integrate(samples[k - 1], samples[k]);
}

Eigen::Matrix3d Preintegration::deltaR(const ImuBias& b) const {
  return dR_ * expSO3(dR_dbg() * (b.gyro - bias_lin_.gyro));
}
Eigen::Vector3d Preintegration::deltaV(const ImuBias& b) const {
  return dv_ + dV_dbg() * (b.gyro - bias_lin_.gyro) + dV_dba() * (b.accel - bias_lin_.accel);
}
Eigen::Vector3d Preintegration::deltaP(const ImuBias& b) const {
  return dp_ + dP_dbg() * (b.gyro - bias_lin_.gyro) + dP_dba() * (b.accel - bias_lin_.accel);
}

Eigen::Matrix<double, 6, 6> Preintegration::biasWalkCovariance() const {
  Eigen::Matrix<double, 6, 1> d;
  d << Eigen::Vector3d::Constant(noise_.gyro_random_walk * noise_.gyro_random_walk * dt_),
      Eigen::Vector3d::Constant(noise_.accel_random_walk * noise_.accel_random_walk * dt_);
  return d.asDiagonal();
}

}  // namespace canyon::imu
