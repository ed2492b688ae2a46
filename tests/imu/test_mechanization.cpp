// Strapdown mechanization in the Earth-fixed ENU frame: a stationary IMU reading Earth rate and
// gravity stays put; error-free samples of a smooth trajectory integrate back to the truth.
#include <gtest/gtest.h>

#include <iostream>

#include "imu/mechanization.h"
#include "imu/so3.h"
#include "imu_test_trajectory.h"

using namespace canyon::imu;
using canyon::imu::test::kOrigin;
using canyon::imu::test::kT0;
using canyon::imu::test::TruthTrajectory;

namespace {

double attitudeError(const NavState& a, const Eigen::Matrix3d& R) {
  return logSO3(a.q_w_b.toRotationMatrix().transpose() * R).norm();
}

// A level-ish IMU at rest 2 m above the origin: w = R_b_w Omega, f = -R_b_w g(p).
ImuSamples stationary(const LocalLevelFrame& frame, const Eigen::Matrix3d& R_w_b, const Eigen::Vector3d& p,
                      double duration_s, int64_t step_ns) {
  ImuSamples s;
  const auto n = static_cast<int64_t>(duration_s * 1e9) / step_ns;
  for (int64_t k = 0; k <= n; ++k)
    s.push_back({kT0 + k * step_ns, R_w_b.transpose() * frame.omegaIe(), -R_w_b.transpose() * frame.gravity(p)});
  return s;
}

}  // namespace

TEST(Mechanization, StationaryImuStaysPut) {
  const LocalLevelFrame frame(kOrigin);
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(0.02, -0.03, 1.1));
  const Eigen::Vector3d p(0.0, 0.0, 2.0);
  const ImuSamples s = stationary(frame, R, p, 600.0, 10'000'000);  // 10 min at 100 Hz
  const NavState x0{kT0, Eigen::Quaterniond(R), p, Eigen::Vector3d::Zero()};
  const NavState end = mechanize(frame, x0, {}, s).back();
  EXPECT_LT((end.p_w - p).norm(), 1e-4);
  EXPECT_LT(end.v_w.norm(), 1e-6);
  EXPECT_LT(attitudeError(end, R), 1e-9);
  // Without the Earth rate the same samples look like a slow rotation: the solution runs away.
  const NavState flat = mechanize(frame, x0, {}, s, false).back();
  std::cout << "stationary 600 s: drift " << (end.p_w - p).norm() << " m with Earth rate, "
            << (flat.p_w - p).norm() << " m without\n";
  EXPECT_GT((flat.p_w - p).norm(), 100.0);
}

TEST(Mechanization, SyntheticTrajectoryIntegratesBackToTruth) {
  const TruthTrajectory traj;
  const int64_t t1 = kT0 + 60 * canyon::kNsPerSec;
  const ImuSamples s = traj.samples(kT0, t1, 5'000'000);  // 60 s at 200 Hz
  const auto out = mechanize(traj.frame(), traj.nav(kT0), {}, s);
  ASSERT_EQ(out.size(), s.size());
  const NavState& end = out.back();
  const NavState truth = traj.nav(t1);
  const double ep = (end.p_w - truth.p_w).norm(), ev = (end.v_w - truth.v_w).norm();
  const double ea = attitudeError(end, truth.q_w_b.toRotationMatrix());
  std::cout << "60 s trajectory: position " << ep << " m, velocity " << ev << " m/s, attitude " << ea << " rad\n";
  EXPECT_LT(ep, 0.01);
  EXPECT_LT(ev, 5e-4);
  EXPECT_LT(ea, 1e-6);
  // The path covers ~ 150 m: this is not a trivial pass.
  EXPECT_GT((truth.p_w - traj.nav(kT0).p_w).norm(), 50.0);
}

TEST(Mechanization, PropagateBetweenOffGridTimes) {
  const TruthTrajectory traj;
  const ImuSamples s = traj.samples(kT0, kT0 + 10 * canyon::kNsPerSec, 5'000'000);
  const int64_t ta = kT0 + 1'234'567'891, tb = kT0 + 4'987'654'321;
  NavState out;
  ASSERT_TRUE(propagate(traj.frame(), traj.nav(ta), {}, s, tb, out));
  EXPECT_EQ(out.stamp_ns, tb);
  EXPECT_LT((out.p_w - traj.nav(tb).p_w).norm(), 1e-3);
  EXPECT_LT(attitudeError(out, traj.R(TruthTrajectory::seconds(tb))), 1e-6);
  EXPECT_FALSE(propagate(traj.frame(), traj.nav(ta), {}, s, kT0 + 11 * canyon::kNsPerSec, out));
}

TEST(EarthModel, NormalGravityAndFrame) {
  EXPECT_NEAR(normalGravity(0.0, 0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(normalGravity(90.0 * canyon::kDeg, 0.0), 9.8321849378, 1e-8);
  EXPECT_NEAR(normalGravity(45.0 * canyon::kDeg, 1000.0) - normalGravity(45.0 * canyon::kDeg, 0.0), -3.086e-3, 2e-5);
  const LocalLevelFrame f(kOrigin);
  EXPECT_NEAR(f.omegaIe().norm(), canyon::kOmegaEarth, 1e-18);
  EXPECT_NEAR(f.omegaIe().x(), 0.0, 1e-18);
  const Eigen::Vector3d g0 = f.gravity(Eigen::Vector3d::Zero());
  EXPECT_NEAR(g0.head<2>().norm(), 0.0, 1e-9);
  // 1 km east the vertical has turned by ~ 1 km / R = 1.6e-4 rad towards the origin.
  const Eigen::Vector3d g1 = f.gravity(Eigen::Vector3d(1000.0, 0.0, 0.0));
  EXPECT_NEAR(g1.x() / g1.norm(), -1000.0 / 6.39e6, 2e-6);
}
