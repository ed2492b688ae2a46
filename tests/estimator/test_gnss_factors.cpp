#include <gtest/gtest.h>

#include <random>

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>

#include "common/geodesy.h"
#include "estimator/dd_factors.h"
#include "estimator/motion_factors.h"

using namespace canyon;
using namespace canyon::estimator;

namespace {

const Eigen::Vector3d kBase = geodeticToEcef({35.13 * kDeg, 136.97 * kDeg, 100.0});

// Satellites 20200 km above the ground in a spread of directions.
std::vector<Eigen::Vector3d> satellites() {
  std::vector<Eigen::Vector3d> s;
  const double az[] = {0.3, 1.4, 2.2, 3.1, 4.0, 5.2};
  const double el[] = {1.2, 0.5, 0.8, 0.3, 0.9, 0.6};
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d enu(std::cos(el[i]) * std::sin(az[i]), std::cos(el[i]) * std::cos(az[i]), std::sin(el[i]));
    s.push_back(enuToEcef(enu * 2.02e7, kBase));
  }
  return s;
}

// A consistent group: observations generated from rover position p_true and ambiguities n.
std::vector<DdSatellite> makeGroup(const Eigen::Vector3d& p_true, const std::vector<double>& n, double lambda) {
  std::vector<DdSatellite> g;
  const auto sats = satellites();
  for (std::size_t i = 0; i < sats.size(); ++i) {
    DdSatellite d;
    d.sat_pos_rover = sats[i];
    d.base_range_m = sagnacRange(sats[i], kBase);
    d.wavelength_m = lambda;
    d.sd_sigma_m = 0.003 * (1.0 + static_cast<double>(i) * 0.2);
    d.sd_obs_m = sagnacRange(sats[i], p_true) - d.base_range_m + (lambda > 0 ? lambda * n[i] : 0.0);
    g.push_back(d);
  }
  return g;
}

void expectJacobiansOk(const ceres::CostFunction& f, std::vector<double*> params) {
  ceres::NumericDiffOptions o;
  o.relative_step_size = 1e-7;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&f, no_manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(params.data(), 1e-6, &res)) << res.error_log;
}

}  // namespace

TEST(DdFactors, SagnacRangeGradient) {
  const Eigen::Vector3d s = satellites()[2];
  Eigen::Vector3d g;
  sagnacRange(s, kBase, &g);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = 10.0;  // range ~2e7 m: a long step keeps round-off (~4e-9 m) small
    const double num = (sagnacRange(s, kBase + d) - sagnacRange(s, kBase - d)) / 20.0;
    EXPECT_NEAR(g(k), num, 1e-9);
  }
}

TEST(DdFactors, CodeResidualZeroAtTruthAndJacobian) {
  const Eigen::Vector3d p = kBase + Eigen::Vector3d(1200.0, -800.0, 300.0);
  DdCodeFactor f(makeGroup(p, {}, 0.0));
  EXPECT_LT(f.rawResiduals(p).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::Vector3d x = p + Eigen::Vector3d(3.0, -2.0, 5.0);
  expectJacobiansOk(f, {x.data()});
}

TEST(DdFactors, PhaseResidualZeroAtTruthAndJacobian) {
  const Eigen::Vector3d p = kBase + Eigen::Vector3d(10.0, 4.0, -2.0);
  const std::vector<double> n{12, -5, 100, 7, -33, 2};
  DdPhaseFactor f(makeGroup(p, n, 0.19));
  Eigen::VectorXd nv = Eigen::Map<const Eigen::VectorXd>(n.data(), 6);
  EXPECT_LT(f.rawResiduals(p, nv).cwiseAbs().maxCoeff(), 1e-6);
  // A common shift of all SD ambiguities is invisible to double differences.
  EXPECT_LT(f.rawResiduals(p, nv.array() + 3.0).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::Vector3d x = p + Eigen::Vector3d(0.3, -0.2, 0.1);
  std::vector<double> amb(n.begin(), n.end());
  amb[3] += 0.4;
  std::vector<double*> params{x.data()};
  for (auto& a : amb) params.push_back(&a);
  expectJacobiansOk(f, params);
}

TEST(DdFactors, WhiteningInvertsTheDdCovariance) {
  const auto g = makeGroup(kBase, {}, 0.0);
  const Eigen::MatrixXd W = ddWhitening(g);
  const int n = static_cast<int>(g.size()) - 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(n, n, g[0].sd_sigma_m * g[0].sd_sigma_m);
  for (int i = 0; i < n; ++i) C(i, i) += std::pow(g[static_cast<std::size_t>(i + 1)].sd_sigma_m, 2);
  EXPECT_TRUE((W * C * W.transpose()).isApprox(Eigen::MatrixXd::Identity(n, n), 1e-9));
}

// A small solve from a perturbed start converges to the truth (code only, then code + phase with
// the ambiguities held at their true integers).
TEST(DdFactors, SolveFromPerturbedStart) {
  const Eigen::Vector3d p = kBase + Eigen::Vector3d(500.0, 200.0, -50.0);
  const std::vector<double> n{3, 1, -4, 1, 5, -9};
  ceres::Problem problem;
  Eigen::Vector3d x = p + Eigen::Vector3d(40.0, -30.0, 20.0);
  problem.AddResidualBlock(new DdCodeFactor(makeGroup(p, {}, 0.0)), nullptr, x.data());
  std::vector<double> amb(n.begin(), n.end());
  auto* phase = new DdPhaseFactor(makeGroup(p, n, 0.19));
  std::vector<double*> params{x.data()};
  for (auto& a : amb) params.push_back(&a);
  problem.AddResidualBlock(phase, nullptr, params);
  for (auto& a : amb) problem.SetParameterBlockConstant(&a);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  EXPECT_LT((x - p).norm(), 1e-4) << sum.BriefReport();
}

TEST(MotionFactors, ConstantVelocityJacobianAndZeroResidual) {
  const Geodetic g = ecefToGeodetic(kBase);
  ConstantVelocityFactor f(0.5, 1.0, 0.1, rotEcefToEnu(g.lat, g.lon));
  Eigen::Vector3d p0 = kBase, v0(10, 2, 0), v1(10, 2, 0);
  Eigen::Vector3d p1 = p0 + 0.5 * v0;
  double r[6];
  const double* params[] = {p0.data(), v0.data(), p1.data(), v1.data()};
  f.Evaluate(params, r, nullptr);
  for (double ri : r) EXPECT_NEAR(ri, 0.0, 1e-9);
  p1 += Eigen::Vector3d(0.1, 0.2, -0.1);
  v1 += Eigen::Vector3d(0.5, 0.0, 0.1);
  expectJacobiansOk(f, {p0.data(), v0.data(), p1.data(), v1.data()});
}

TEST(MotionFactors, DopplerAndClockDriftJacobians) {
  const Eigen::Vector3d u = (satellites()[1] - kBase).normalized();
  const Eigen::Vector3d vs(1000.0, -2000.0, 500.0), v(5.0, -3.0, 0.2);
  const double drift = 12.0, sat_drift = 0.3;
  const double obs = u.dot(vs - v) + drift - sat_drift;
  DopplerFactor f(u, vs, sat_drift, obs, 0.05);
  Eigen::Vector3d x = v;
  double d = drift, r = 0.0;
  const double* params[] = {x.data(), &d};
  f.Evaluate(params, &r, nullptr);
  EXPECT_NEAR(r, 0.0, 1e-9);
  x += Eigen::Vector3d(0.3, 0.1, -0.2);
  expectJacobiansOk(f, {x.data(), &d});
  ClockDriftFactor c(1.0, 0.1);
  double d0 = 1.0, d1 = 1.3;
  expectJacobiansOk(c, {&d0, &d1});
}

TEST(MotionFactors, ZeroVelocityResidualAndJacobian) {
  ZeroVelocityFactor f(0.02);
  Eigen::Vector3d v(0.01, -0.04, 0.002);
  double r[3];
  const double* params[] = {v.data()};
  f.Evaluate(params, r, nullptr);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], v(i) / 0.02, 1e-12);
  expectJacobiansOk(f, {v.data()});
}
