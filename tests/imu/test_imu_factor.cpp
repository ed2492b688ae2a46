// ImuFactor / imuResidual: zero at simulated truth (with Earth rotation), analytic Jacobians
// against central differences on the manifold, Ceres' GradientChecker, a small solve.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>

#include "imu/imu_factor.h"
#include "imu/so3.h"
#include "imu_test_trajectory.h"

using namespace canyon::imu;
using canyon::imu::test::kT0;
using canyon::imu::test::TruthTrajectory;

namespace {

constexpr int64_t kStep = 5'000'000;  // 200 Hz
constexpr int64_t kTi = kT0 + 3 * canyon::kNsPerSec, kTj = kTi + canyon::kNsPerSec;

ImuNoise testNoise() {
  ImuNoise n;
  n.gyro_noise_density = 1e-3;
  n.accel_noise_density = 1e-2;
  n.gyro_random_walk = 1e-4;
  n.accel_random_walk = 1e-3;
  return n;
}

struct TestSetup {
  TruthTrajectory traj;
  ImuBias bias{Eigen::Vector3d(0.004, -0.003, 0.002), Eigen::Vector3d(0.05, -0.08, 0.1)};
  std::shared_ptr<Preintegration> pre;
  ImuEarth earth;
  ImuState si, sj;
  TestSetup() {
    pre = std::make_shared<Preintegration>(bias, testNoise());
    pre->integrate(traj.samples(kTi, kTj, kStep, bias));
    si = traj.state(kTi, bias);
    sj = traj.state(kTj, bias);
    earth.omega_ie_w = traj.frame().omegaIe();
    earth.gravity_w = traj.frame().gravity(0.5 * (si.p_w + sj.p_w));
  }
};

ImuState perturbed(const ImuState& s, double k) {
  ImuState o = s;
  o.R_w_b = s.R_w_b * expSO3(Eigen::Vector3d(0.02, -0.01, 0.03) * k);
  o.p_w += Eigen::Vector3d(0.3, -0.2, 0.1) * k;
  o.v_w += Eigen::Vector3d(-0.1, 0.2, 0.05) * k;
  o.bias.gyro += Eigen::Vector3d(1e-3, -2e-3, 1e-3) * k;
  o.bias.accel += Eigen::Vector3d(0.02, 0.01, -0.03) * k;
  return o;
}

// Applies tangent step d (dim 3 or 6) to block `blk` (0 R, 1 p, 2 v, 3 b) of a state.
ImuState step(ImuState s, int blk, const Eigen::VectorXd& d) {
  if (blk == 0) s.R_w_b = s.R_w_b * expSO3(d);
  if (blk == 1) s.p_w += d;
  if (blk == 2) s.v_w += d;
  if (blk == 3) {
    s.bias.gyro += d.head<3>();
    s.bias.accel += d.tail<3>();
  }
  return s;
}

}  // namespace

TEST(ImuResidual, ZeroAtSimulatedTruth) {
  const TestSetup su;
  const Vector15 r = imuResidual(*su.pre, su.earth, su.si, su.sj);
  EXPECT_LT(r.segment<3>(0).norm(), 1e-7) << r.transpose();
  EXPECT_LT(r.segment<3>(3).norm(), 2e-6) << r.transpose();
  EXPECT_LT(r.segment<3>(6).norm(), 2e-6) << r.transpose();
  EXPECT_EQ(r.tail<6>().norm(), 0.0);
  // The Earth terms matter: leaving out Omega gives residuals far above the ones at truth.
  ImuEarth flat = su.earth;
  flat.omega_ie_w.setZero();
  const Vector15 r0 = imuResidual(*su.pre, flat, su.si, su.sj);
  std::cout << "residual at truth |r_R| " << r.segment<3>(0).norm() << " |r_v| " << r.segment<3>(3).norm()
            << " |r_p| " << r.segment<3>(6).norm() << "; without Earth terms " << r0.segment<3>(0).norm() << " "
            << r0.segment<3>(3).norm() << " " << r0.segment<3>(6).norm() << "\n";
  EXPECT_GT(r0.segment<3>(0).norm(), 50 * r.segment<3>(0).norm() + 5e-5);
  EXPECT_GT(r0.segment<3>(3).norm(), 20 * r.segment<3>(3).norm());
  // Whitened: the factor's cost at truth is tiny compared with one sigma.
  ImuFactor f(su.pre, su.earth);
  EXPECT_LT((f.sqrtInformation() * r).norm(), 0.05);
}

TEST(ImuResidual, JacobiansMatchCentralDifferencesOnTheManifold) {
  const TestSetup su;
  const ImuState si = perturbed(su.si, 1.0), sj = perturbed(su.sj, -0.7);
  ImuResidualJacobians J;
  imuResidual(*su.pre, su.earth, si, sj, &J);
  const Mat15x3* Ji[3] = {&J.R_i, &J.p_i, &J.v_i};
  const Mat15x3* Jj[3] = {&J.R_j, &J.p_j, &J.v_j};
  const double h = 1e-6;
  for (int side = 0; side < 2; ++side) {
    for (int blk = 0; blk < 4; ++blk) {
      const int n = blk == 3 ? 6 : 3;
      Eigen::MatrixXd num(15, n);
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
        d(k) = h;
        const ImuState ip = side ? si : step(si, blk, d), im = side ? si : step(si, blk, -d);
        const ImuState jp = side ? step(sj, blk, d) : sj, jm = side ? step(sj, blk, -d) : sj;
        num.col(k) = (imuResidual(*su.pre, su.earth, ip, jp) - imuResidual(*su.pre, su.earth, im, jm)) / (2 * h);
      }
      const Eigen::MatrixXd ana = blk == 3 ? Eigen::MatrixXd(side ? J.b_j : J.b_i)
                                           : Eigen::MatrixXd(side ? *Jj[blk] : *Ji[blk]);
      EXPECT_LT((ana - num).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, num.cwiseAbs().maxCoeff()))
          << "side " << side << " block " << blk << "\nanalytic\n" << ana << "\nnumeric\n" << num;
    }
  }
}

TEST(ImuFactor, GradientCheckerWithQuaternionManifold) {
  const TestSetup su;
  const ImuState si = perturbed(su.si, 0.5), sj = perturbed(su.sj, -0.5);
  auto pack = [](const ImuState& s, Eigen::Quaterniond& q, Eigen::Vector3d& p, Eigen::Vector3d& v,
                 Eigen::Matrix<double, 6, 1>& b) {
    q = Eigen::Quaterniond(s.R_w_b);
    p = s.p_w;
    v = s.v_w;
    b << s.bias.gyro, s.bias.accel;
  };
  Eigen::Quaterniond qi, qj;
  Eigen::Vector3d pi, vi, pj, vj;
  Eigen::Matrix<double, 6, 1> bi, bj;
  pack(si, qi, pi, vi, bi);
  pack(sj, qj, pj, vj, bj);
  ImuFactor f(su.pre, su.earth);
  ceres::EigenQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds{&qm, nullptr, nullptr, nullptr, &qm, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions o;
  o.relative_step_size = 1e-7;
  ceres::GradientChecker checker(&f, &manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  double* params[] = {qi.coeffs().data(), pi.data(), vi.data(), bi.data(),
                      qj.coeffs().data(), pj.data(), vj.data(), bj.data()};
  EXPECT_TRUE(checker.Probe(params, 1e-5, &res)) << res.error_log;
}

// State j solved from a perturbed start with state i held fixed converges to the truth.
TEST(ImuFactor, SolveFromPerturbedStart) {
  const TestSetup su;
  Eigen::Quaterniond qi(su.si.R_w_b), qj(su.sj.R_w_b * expSO3(Eigen::Vector3d(0.05, -0.04, 0.08)));
  Eigen::Vector3d pi = su.si.p_w, vi = su.si.v_w;
  Eigen::Vector3d pj = su.sj.p_w + Eigen::Vector3d(1.0, -0.5, 0.3), vj = su.sj.v_w + Eigen::Vector3d(0.3, 0.2, -0.1);
  Eigen::Matrix<double, 6, 1> bi, bj;
  bi << su.bias.gyro, su.bias.accel;
  bj = bi + Eigen::Matrix<double, 6, 1>::Constant(0.01);
  ceres::Problem problem;
  problem.AddResidualBlock(new ImuFactor(su.pre, su.earth), nullptr, qi.coeffs().data(), pi.data(), vi.data(),
                           bi.data(), qj.coeffs().data(), pj.data(), vj.data(), bj.data());
  problem.SetManifold(qi.coeffs().data(), new ceres::EigenQuaternionManifold);
  problem.SetManifold(qj.coeffs().data(), new ceres::EigenQuaternionManifold);
  for (double* b : {qi.coeffs().data(), pi.data(), vi.data(), bi.data()}) problem.SetParameterBlockConstant(b);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  EXPECT_TRUE(sum.IsSolutionUsable()) << sum.BriefReport();
  EXPECT_LT(logSO3(qj.toRotationMatrix().transpose() * su.sj.R_w_b).norm(), 1e-6);
  EXPECT_LT((pj - su.sj.p_w).norm(), 1e-4);
  EXPECT_LT((vj - su.sj.v_w).norm(), 1e-4);
  EXPECT_LT((bj - bi).norm(), 1e-8);
}

TEST(BiasRandomWalkFactor, ResidualAndJacobians) {
  BiasRandomWalkFactor f(0.5, 1e-4, 1e-3);
  Eigen::Matrix<double, 6, 1> bi = Eigen::Matrix<double, 6, 1>::Constant(0.01), bj = bi;
  bj(0) += 1e-4 * std::sqrt(0.5);  // one sigma on the first gyro axis
  const double* p[] = {bi.data(), bj.data()};
  double r[6];
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  EXPECT_NEAR(r[0], 1.0, 1e-9);
  EXPECT_NEAR(r[3], 0.0, 1e-12);
  ceres::NumericDiffOptions o;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&f, no_manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  double* params[] = {bi.data(), bj.data()};
  EXPECT_TRUE(checker.Probe(params, 1e-7, &res)) << res.error_log;
}
