// Preintegration: bias Jacobians against central differences, first-order bias correction,
// and the propagated covariance against Monte Carlo.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "imu/preintegration.h"
#include "imu/so3.h"
#include "imu_test_trajectory.h"

using namespace canyon::imu;
using canyon::imu::test::kT0;
using canyon::imu::test::TruthTrajectory;

namespace {

constexpr int64_t kStep = 5'000'000;  // 200 Hz

ImuNoise testNoise() {
  ImuNoise n;
  n.gyro_noise_density = 2e-3;
  n.accel_noise_density = 2e-2;
  n.gyro_random_walk = 1e-4;
  n.accel_random_walk = 1e-3;
  return n;
}

Preintegration integrate(const ImuSamples& s, const ImuBias& b) {
  Preintegration p(b, testNoise());
  p.integrate(s);
  return p;
}

// [Log(R0^T R), v - v0, p - p0] of a preintegration against a reference one.
Eigen::Matrix<double, 9, 1> deltaDiff(const Eigen::Matrix3d& R, const Eigen::Vector3d& v, const Eigen::Vector3d& p,
                                      const Preintegration& ref) {
  Eigen::Matrix<double, 9, 1> d;
  d << logSO3(ref.deltaR().transpose() * R), v - ref.deltaV(), p - ref.deltaP();
  return d;
}

const ImuBias kBias{Eigen::Vector3d(0.01, -0.02, 0.015), Eigen::Vector3d(0.1, 0.05, -0.2)};

}  // namespace

TEST(Preintegration, BiasJacobiansMatchCentralDifferences) {
  const TruthTrajectory traj;
  const ImuSamples s = traj.samples(kT0, kT0 + 2 * canyon::kNsPerSec, kStep, kBias);
  const Preintegration p0 = integrate(s, kBias);
  const double h = 1e-6;
  Preintegration::Mat96 num;
  for (int k = 0; k < 6; ++k) {
    ImuBias bp = kBias, bm = kBias;
    (k < 3 ? bp.gyro : bp.accel)(k % 3) += h;
    (k < 3 ? bm.gyro : bm.accel)(k % 3) -= h;
    const Preintegration pp = integrate(s, bp), pm = integrate(s, bm);
    num.col(k) = (deltaDiff(pp.deltaR(), pp.deltaV(), pp.deltaP(), p0) -
                  deltaDiff(pm.deltaR(), pm.deltaV(), pm.deltaP(), p0)) /
                 (2 * h);
  }
  const Preintegration::Mat96& J = p0.biasJacobian();
  EXPECT_LT((J - num).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, num.cwiseAbs().maxCoeff()))
      << "analytic\n" << J << "\nnumeric\n" << num;
  EXPECT_GT(J.cwiseAbs().maxCoeff(), 0.5);  // not trivially zero: dp/dba ~ Dt^2 / 2
}

// The corrected increments agree with a re-integration at b_lin + db up to O(|db|^2):
// halving db divides the error by ~4, and the error is far below the uncorrected difference.
TEST(Preintegration, BiasCorrectionIsFirstOrderAccurate) {
  const TruthTrajectory traj;
  const ImuSamples s = traj.samples(kT0, kT0 + canyon::kNsPerSec, kStep, kBias);
  const Preintegration p0 = integrate(s, kBias);
  const ImuBias db{Eigen::Vector3d(2e-3, -3e-3, 1e-3), Eigen::Vector3d(0.05, -0.04, 0.03)};
  double err[2] = {0, 0}, uncorrected = 0;
  for (int half = 0; half < 2; ++half) {
    const double sc = half ? 0.5 : 1.0;
    const ImuBias b{kBias.gyro + sc * db.gyro, kBias.accel + sc * db.accel};
    const Preintegration p1 = integrate(s, b);
    const auto e = deltaDiff(p0.deltaR(b), p0.deltaV(b), p0.deltaP(b), p1);
    err[half] = e.norm();
    if (!half) uncorrected = deltaDiff(p0.deltaR(), p0.deltaV(), p0.deltaP(), p1).norm();
  }
  EXPECT_LT(err[0], 0.01 * uncorrected) << err[0] << " vs " << uncorrected;
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.5) << err[0] << " " << err[1];
}

// 2000 noisy runs over 1 s at 200 Hz: sample covariance of the increment errors against the
// propagated covariance (diagonal within 12 %, correlations within 0.08 ~ 3.5 / sqrt(runs), NEES ~ 9).
TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  const TruthTrajectory traj;
  const ImuSamples s = traj.samples(kT0, kT0 + canyon::kNsPerSec, kStep);
  const ImuNoise noise = testNoise();
  Preintegration ref(ImuBias{}, noise);
  ref.integrate(s);
  const Preintegration::Mat9& P = ref.covariance();
  const double dt = 1e-9 * static_cast<double>(kStep);
  const double sg = noise.gyro_noise_density / std::sqrt(dt), sa = noise.accel_noise_density / std::sqrt(dt);

  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01;
  const int runs = 2000;
  Preintegration::Mat9 S = Preintegration::Mat9::Zero();
  double nees = 0.0;
  const Preintegration::Mat9 Pinv = P.inverse();
  for (int r = 0; r < runs; ++r) {
    ImuSamples noisy = s;
    for (auto& x : noisy) {
      for (int k = 0; k < 3; ++k) {
        x.gyro_b(k) += sg * n01(rng);
        x.accel_b(k) += sa * n01(rng);
      }
    }
    Preintegration p(ImuBias{}, noise);
    p.integrate(noisy);
    const auto e = deltaDiff(p.deltaR(), p.deltaV(), p.deltaP(), ref);
    S += e * e.transpose();
    nees += e.dot(Pinv * e);
  }
  S /= runs;
  nees /= runs;
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(S(k, k) / P(k, k), 1.0, 0.12) << "diagonal " << k;
  for (int a = 0; a < 9; ++a)
    for (int b = 0; b < a; ++b) {
      const double rs = S(a, b) / std::sqrt(S(a, a) * S(b, b)), rp = P(a, b) / std::sqrt(P(a, a) * P(b, b));
      EXPECT_NEAR(rs, rp, 0.08) << "correlation " << a << "," << b;
    }
  EXPECT_NEAR(nees / 9.0, 1.0, 0.06);
  std::cout << "MC/propagated variance:";
  for (int k = 0; k < 9; ++k) std::cout << " " << S(k, k) / P(k, k);
  std::cout << "  NEES/9 " << nees / 9.0 << "\n";
}

// The midpoint scheme on error-free samples reproduces the increments of the true motion
// (Earth rotation is absent here: flat non-rotating frame, constant gravity).
TEST(Preintegration, MatchesTrueIncrementsWithoutEarthRotation) {
  canyon::imu::LocalLevelFrame frame(canyon::imu::test::kOrigin);
  const TruthTrajectory traj(frame);
  const ImuSamples s = traj.samples(kT0, kT0 + canyon::kNsPerSec, kStep);
  Preintegration p(ImuBias{}, testNoise());
  p.integrate(s);
  EXPECT_NEAR(p.dt(), 1.0, 1e-12);
  const Eigen::Matrix3d Ri = traj.R(0.0), Rj = traj.R(1.0);
  // With Omega != 0 the exact relation is R_j = Exp(-Omega Dt) R_i dR (imu_residual.h).
  const Eigen::Matrix3d pred = expSO3(-frame.omegaIe() * 1.0) * Ri * p.deltaR();
  EXPECT_LT(logSO3(pred.transpose() * Rj).norm(), 1e-7);
}
