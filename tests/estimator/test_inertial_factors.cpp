// rtk-ins factors: the lever-arm adapter on DD code, DD phase and Doppler, the ECEF adapter of the
// IMU factor, and marginalization of inertial states (quaternion blocks), all against central
// differences on the quaternion manifold.
#include <gtest/gtest.h>

#include <memory>

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>

#include "../imu/imu_test_trajectory.h"
#include "common/geodesy.h"
#include "estimator/body_offset_factor.h"
#include "estimator/dd_factors.h"
#include "estimator/ecef_imu_factor.h"
#include "estimator/marginalization.h"
#include "estimator/motion_factors.h"
#include "imu/preintegration.h"

using namespace canyon;
using namespace canyon::estimator;

namespace {

const Eigen::Vector3d kBase = geodeticToEcef({35.13 * kDeg, 136.97 * kDeg, 100.0});
const Eigen::Matrix3d kR_e_w = rotEcefToEnu(35.13 * kDeg, 136.97 * kDeg).transpose();
const Eigen::Vector3d kLever(0.3, -0.2, 0.45);

std::vector<DdSatellite> makeGroup(const Eigen::Vector3d& p_ant, double lambda) {
  const double az[] = {0.3, 1.4, 2.2, 3.1, 4.0, 5.2}, el[] = {1.2, 0.5, 0.8, 0.3, 0.9, 0.6};
  std::vector<DdSatellite> g;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d enu(std::cos(el[i]) * std::sin(az[i]), std::cos(el[i]) * std::cos(az[i]), std::sin(el[i]));
    DdSatellite d;
    d.sat_pos_rover = enuToEcef(enu * 2.02e7, kBase);
    d.base_range_m = sagnacRange(d.sat_pos_rover, kBase);
    d.wavelength_m = lambda;
    d.sd_sigma_m = lambda > 0 ? 0.003 : 0.3;
    d.sd_obs_m = sagnacRange(d.sat_pos_rover, p_ant) - d.base_range_m + lambda * (3.0 * i - 5.0);
    g.push_back(d);
  }
  return g;
}

void expectJacobiansOk(const ceres::CostFunction& f, std::vector<double*> params, int quat_block,
                       double tol = 1e-6) {
  ceres::EigenQuaternionManifold qm;
  std::vector<const ceres::Manifold*> manifolds(params.size(), nullptr);
  if (quat_block >= 0) manifolds[static_cast<std::size_t>(quat_block)] = &qm;
  ceres::NumericDiffOptions o;
  o.relative_step_size = 1e-7;
  ceres::GradientChecker checker(&f, &manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(params.data(), tol, &res)) << res.error_log;
}

Eigen::Quaterniond someAttitude() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
}

}  // namespace

TEST(InertialFactors, LeverArmDdCodeZeroAtTruthAndJacobian) {
  const Eigen::Quaterniond q = someAttitude();
  const Eigen::Vector3d p_imu = kBase + Eigen::Vector3d(800.0, -300.0, 40.0);
  const Eigen::Vector3d p_ant = p_imu + kR_e_w * (q * kLever);
  BodyOffsetFactor f(new DdCodeFactor(makeGroup(p_ant, 0.0)), kLever, kR_e_w);
  Eigen::Vector3d x = p_imu;
  Eigen::Quaterniond qq = q;
  double r[5];
  const double* params[] = {x.data(), qq.coeffs().data()};
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  for (double ri : r) EXPECT_NEAR(ri, 0.0, 1e-6);
  x += Eigen::Vector3d(0.4, -0.3, 0.2);
  qq = qq * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()));
  expectJacobiansOk(f, {x.data(), qq.coeffs().data()}, 1, 1e-5);  // ECEF-size values: numeric round-off
}

TEST(InertialFactors, LeverArmDdPhaseJacobian) {
  const Eigen::Quaterniond q = someAttitude();
  const Eigen::Vector3d p_imu = kBase + Eigen::Vector3d(20.0, 10.0, -3.0);
  BodyOffsetFactor f(new DdPhaseFactor(makeGroup(p_imu + kR_e_w * (q * kLever), 0.19)), kLever, kR_e_w);
  ASSERT_EQ(f.parameter_block_sizes().size(), 8u);
  Eigen::Vector3d x = p_imu + Eigen::Vector3d(0.05, 0.02, -0.03);
  Eigen::Quaterniond qq = q * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
  std::vector<double> amb{-5, -2, 1, 4.3, 7, 10};
  std::vector<double*> params{x.data(), qq.coeffs().data()};
  for (auto& a : amb) params.push_back(&a);
  expectJacobiansOk(f, params, 1, 1e-4);  // phase-scaled entries: numeric round-off
}

TEST(InertialFactors, NonHolonomicZeroAlongTheBodyAxisAndJacobian) {
  const Eigen::Quaterniond q = someAttitude();
  const Eigen::Matrix3d R_w_e = kR_e_w.transpose();
  NonHolonomicFactor f(R_w_e, 0.1, 0.2);
  // Moving along the body x axis: no residual.
  Eigen::Vector3d v = kR_e_w * (q * Eigen::Vector3d(7.0, 0.0, 0.0));
  Eigen::Quaterniond qq = q;
  double r[2];
  const double* params[] = {qq.coeffs().data(), v.data()};
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  // Sliding left at 0.3 m/s and sinking at 0.1 m/s: r = (0.3 / 0.1, -0.1 / 0.2).
  v = kR_e_w * (q * Eigen::Vector3d(7.0, 0.3, -0.1));
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 3.0, 1e-9);
  EXPECT_NEAR(r[1], -0.5, 1e-9);
  qq = qq * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 1).normalized()));
  expectJacobiansOk(f, {qq.coeffs().data(), v.data()}, 0);
}

TEST(InertialFactors, LeverArmDopplerJacobian) {
  const Eigen::Vector3d u = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d w_b(0.02, -0.01, 0.5);
  DopplerFactor* d = new DopplerFactor(u, Eigen::Vector3d(1000.0, -2000.0, 500.0), 0.3, 120.0, 0.05);
  BodyOffsetFactor f(d, w_b.cross(kLever), kR_e_w);
  Eigen::Vector3d v(5.0, -3.0, 0.2);
  Eigen::Quaterniond q = someAttitude();
  double drift = 12.0;
  expectJacobiansOk(f, {v.data(), q.coeffs().data(), &drift}, 1);
  // The offset velocity is v + R_e_w R (w x l).
  const Eigen::Vector3d y = f.offsetPoint(v.data(), q.coeffs().data());
  EXPECT_LT((y - v - kR_e_w * (q * w_b.cross(kLever))).norm(), 1e-12);
}

namespace {
using imu::test::kT0;
using imu::test::TruthTrajectory;

struct ImuPair {
  TruthTrajectory traj{imu::LocalLevelFrame(ecefToGeodetic(kBase))};
  std::shared_ptr<imu::Preintegration> pre;
  imu::ImuEarth earth;
  int64_t ti = kT0 + 2 * kNsPerSec, tj = ti + kNsPerSec / 2;
  ImuPair() {
    pre = std::make_shared<imu::Preintegration>(imu::ImuBias{}, imu::ImuNoise{});
    pre->integrate(traj.samples(ti, tj, 5'000'000));
    earth.gravity_w = traj.frame().gravity(0.5 * (traj.p(TruthTrajectory::seconds(ti)) + traj.p(TruthTrajectory::seconds(tj))));
    earth.omega_ie_w = traj.frame().omegaIe();
  }
  EcefImuFactor factor() const {
    return EcefImuFactor(pre, earth, traj.frame().originEcef(), traj.frame().R_w_e());
  }
};
}  // namespace

TEST(InertialFactors, EcefImuFactorZeroAtTruthAndJacobian) {
  const ImuPair s;
  const EcefImuFactor f = s.factor();
  const imu::LocalLevelFrame& fr = s.traj.frame();
  const imu::NavState a = s.traj.nav(s.ti), b = s.traj.nav(s.tj);
  Eigen::Quaterniond qi = a.q_w_b, qj = b.q_w_b;
  Eigen::Vector3d pi = fr.toEcef(a.p_w), vi = fr.R_w_e().transpose() * a.v_w;
  Eigen::Vector3d pj = fr.toEcef(b.p_w), vj = fr.R_w_e().transpose() * b.v_w;
  Eigen::Matrix<double, 6, 1> bi = Eigen::Matrix<double, 6, 1>::Zero(), bj = bi;
  double r[15];
  const double* params[] = {qi.coeffs().data(), pi.data(), vi.data(), bi.data(),
                            qj.coeffs().data(), pj.data(), vj.data(), bj.data()};
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  // Whitened: |r| in sigmas; the ideal samples leave only the model's second-order terms.
  const double rnorm = Eigen::Map<Eigen::Matrix<double, 15, 1>>(r).norm();
  EXPECT_LT(rnorm, 0.05);

  pj += Eigen::Vector3d(0.3, -0.2, 0.1);
  vi += Eigen::Vector3d(0.1, 0.05, -0.02);
  qj = qj * Eigen::Quaterniond(Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()));
  bi << 1e-3, -2e-3, 5e-4, 0.02, -0.01, 0.03;
  ceres::EigenQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds{&qm, nullptr, nullptr, nullptr, &qm, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions o;
  o.relative_step_size = 1e-7;
  ceres::GradientChecker checker(&f, &manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  double* p[] = {qi.coeffs().data(), pi.data(), vi.data(), bi.data(), qj.coeffs().data(), pj.data(), vj.data(), bj.data()};
  EXPECT_TRUE(checker.Probe(p, 1e-5, &res)) << res.error_log;
}

// Marginalizing an inertial state (a quaternion block among others) leaves a prior whose
// Jacobians in the kept quaternion block match central differences on the manifold, and whose
// minimum is the joint solution (a tangent-size bookkeeping error would break both).
TEST(InertialFactors, MarginalizationOfQuaternionStates) {
  const ImuPair s;
  const imu::LocalLevelFrame& fr = s.traj.frame();
  ceres::Problem::Options po;
  po.enable_fast_removal = true;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::EigenQuaternionManifold qm;
  const imu::NavState a = s.traj.nav(s.ti), b = s.traj.nav(s.tj);
  Eigen::Quaterniond qi = a.q_w_b, qj = b.q_w_b;
  Eigen::Vector3d pi = fr.toEcef(a.p_w), vi = fr.R_w_e().transpose() * a.v_w;
  Eigen::Vector3d pj = fr.toEcef(b.p_w), vj = fr.R_w_e().transpose() * b.v_w;
  Eigen::Matrix<double, 6, 1> bi = Eigen::Matrix<double, 6, 1>::Zero(), bj = bi;
  problem.AddParameterBlock(qi.coeffs().data(), 4, &qm);
  problem.AddParameterBlock(qj.coeffs().data(), 4, &qm);
  problem.AddResidualBlock(new EcefImuFactor(s.pre, s.earth, fr.originEcef(), fr.R_w_e()), nullptr,
                           {qi.coeffs().data(), pi.data(), vi.data(), bi.data(), qj.coeffs().data(), pj.data(),
                            vj.data(), bj.data()});
  // A full-rank prior on state i (attitude, position, velocity, bias).
  Eigen::VectorXd sig(15);
  sig << Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.05),
      Eigen::Matrix<double, 6, 1>::Constant(1e-3);
  std::vector<MarginalizationPrior::Block> blocks{{qi.coeffs().data(), 4, 3, &qm, qi.coeffs()},
                                                  {pi.data(), 3, 3, nullptr, pi},
                                                  {vi.data(), 3, 3, nullptr, vi},
                                                  {bi.data(), 6, 6, nullptr, bi}};
  problem.AddResidualBlock(new MarginalizationPrior(blocks, sig.cwiseInverse().asDiagonal(), Eigen::VectorXd::Zero(15)),
                           nullptr, {qi.coeffs().data(), pi.data(), vi.data(), bi.data()});
  const auto* prior = marginalize(problem, {qi.coeffs().data(), pi.data(), vi.data(), bi.data()});
  ASSERT_NE(prior, nullptr);
  ASSERT_EQ(prior->blocks().size(), 4u);
  int tangent = 0;
  for (const auto& blk : prior->blocks()) tangent += blk.tangent_size;
  EXPECT_EQ(tangent, 15);
  EXPECT_EQ(prior->num_residuals(), 15);

  // Jacobian check on the prior at a perturbed point.
  qj = qj * Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()));
  pj += Eigen::Vector3d(0.1, 0.1, -0.1);
  std::vector<double*> params = prior->parameterBlocks();
  std::vector<const ceres::Manifold*> manifolds;
  for (const auto& blk : prior->blocks()) manifolds.push_back(blk.manifold);
  ceres::NumericDiffOptions o;
  o.relative_step_size = 1e-7;
  ceres::GradientChecker checker(prior, &manifolds, o);
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(params.data(), 1e-5, &res)) << res.error_log;

  // Solving the remaining problem returns j to the truth it started from.
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  EXPECT_LT((pj - fr.toEcef(b.p_w)).norm(), 1e-3) << sum.BriefReport();
  EXPECT_LT(qj.angularDistance(b.q_w_b), 1e-4);
}
