// In-motion alignment after a standstill (InertialModel::initInMotion with a static anchor): the
// vehicle stands tilted for 10 s, then drives off turning at 0.2 rad/s. The tilt must come from
// the standstill, carried by the gyros, not from the GNSS accelerations, which are set wrong by
// 1 m/s^2 here (what NLOS Doppler does in a canyon): the TRIAD alignment then tilts by degrees.
// The standstill must be confirmed by the GNSS speed (observeStatic): a constant acceleration
// looks stationary to the IMU and would anchor a tilt of atan(a / g).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../imu/imu_test_trajectory.h"
#include "common/geodesy.h"
#include "estimator/inertial_model.h"
#include "imu/so3.h"

using namespace canyon;
using namespace canyon::estimator;
using imu::test::kOrigin;
using imu::test::kT0;

namespace {

constexpr int64_t kStep = 5'000'000;  // 200 Hz
constexpr double kStill = 10.0;        // s standing
constexpr double kTurn = 0.2;          // rad/s after it

struct StandThenTurn {
  imu::LocalLevelFrame frame{kOrigin};
  Eigen::Matrix3d R0 = imu::expSO3(Eigen::Vector3d(0.03, -0.05, 1.0));  // ~2 / 3 deg tilt
  Eigen::Vector3d gyro_bias{2e-3, -1.5e-3, 1e-3};
  imu::ImuSamples samples;

  double since(int64_t t) const { return std::max(0.0, static_cast<double>(t - kT0) * 1e-9 - kStill); }
  Eigen::Matrix3d R(int64_t t) const { return Eigen::AngleAxisd(kTurn * since(t), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R0; }

  explicit StandThenTurn(double duration_s) {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    const imu::ImuNoise noise;
    const double sg = noise.gyro_noise_density * std::sqrt(200.0), sa = noise.accel_noise_density * std::sqrt(200.0);
    const Eigen::Vector3d g = frame.gravity(Eigen::Vector3d::Zero());
    for (int64_t t = kT0; t <= kT0 + static_cast<int64_t>(duration_s * 1e9); t += kStep) {
      const Eigen::Matrix3d Rt = R(t).transpose();
      const double w = t - kT0 > static_cast<int64_t>(kStill * 1e9) ? kTurn : 0.0;
      imu::ImuSample s;
      s.stamp_ns = t;
      s.gyro_b = Rt * (w * Eigen::Vector3d::UnitZ() + frame.omegaIe()) + gyro_bias + sg * Eigen::Vector3d(n(rng), n(rng), n(rng));
      // Forward acceleration of 1 m/s^2 once moving; the turn's centripetal term is left out (the
      // alignment under test does not use the accelerometers in motion).
      const Eigen::Vector3d a_w = w > 0.0 ? Eigen::Vector3d(R(t).col(0).x(), R(t).col(0).y(), 0.0).normalized() : Eigen::Vector3d::Zero();
      s.accel_b = Rt * (a_w - g) + sa * Eigen::Vector3d(n(rng), n(rng), n(rng));
      samples.push_back(s);
    }
  }
  // The velocity along the body x axis, level (no side slip), ECEF.
  Eigen::Vector3d velocityEcef(int64_t t, double speed) const {
    const Eigen::Vector3d x = R(t).col(0);
    return frame.R_w_e().transpose() * (speed * Eigen::Vector3d(x.x(), x.y(), 0.0).normalized());
  }
};

double tiltErrorDeg(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true) {
  const Eigen::Vector3d up_est = R_est.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = R_true.transpose() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)) / kDeg;
}

double headingErrorDeg(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true) {
  const Eigen::Vector3d a = R_est.col(0), b = R_true.col(0);
  return std::abs(std::remainder(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()), 2.0 * M_PI)) / kDeg;
}

}  // namespace

TEST(InertialAlignment, TiltAfterAStandstillComesFromTheGyrosNotFromGnssAcceleration) {
  const StandThenTurn sim(16.0);
  const int64_t t = kT0 + 14'000'000'000;  // 4 s after driving off, 0.8 rad turned
  const GpsTime gt{t};
  const double span = 1.0;
  // The GNSS velocity change over the last second, wrong by 1 m/s^2 across the road.
  const Eigen::Vector3d v_now = sim.velocityEcef(t, 4.0);
  const Eigen::Vector3d side = sim.frame.R_w_e().transpose() * (sim.R(t).col(1));
  const Eigen::Vector3d v_old = sim.velocityEcef(t - 1'000'000'000, 3.0) + 1.0 * side;

  InertialOptions anchored;
  InertialModel with(anchored, sim.samples);
  with.setOrigin(sim.frame.originEcef());
  with.observeStatic(GpsTime{kT0 + 9'500'000'000}, sim.frame.originEcef(), 0.01);  // GNSS: standing
  const auto a = with.initInMotion(gt, v_now, v_old, span);
  ASSERT_TRUE(a);
  const Eigen::Matrix3d Ra = a->q_w_b.toRotationMatrix();
  EXPECT_LT(tiltErrorDeg(Ra, sim.R(t)), 0.2);
  EXPECT_LT(headingErrorDeg(Ra, sim.R(t)), 0.2);
  EXPECT_DOUBLE_EQ(a->tilt_sigma_deg, anchored.anchor_tilt_sigma_deg);
  EXPECT_LT((a->bias.gyro - sim.gyro_bias).norm(), 2e-4);  // Earth rate's horizontal part is left in

  InertialOptions triad_only;
  triad_only.anchor_max_age_s = 0.0;
  InertialModel without(triad_only, sim.samples);
  without.setOrigin(sim.frame.originEcef());
  const auto b = without.initInMotion(gt, v_now, v_old, span);
  ASSERT_TRUE(b);
  EXPECT_GT(tiltErrorDeg(b->q_w_b.toRotationMatrix(), sim.R(t)), 1.0);  // 2.4 deg: what the anchor avoids
  EXPECT_DOUBLE_EQ(b->tilt_sigma_deg, triad_only.init_tilt_sigma_deg);
}

TEST(InertialAlignment, NoAnchorWithoutARecentStandstill) {
  const StandThenTurn sim(16.0);
  InertialOptions o;
  o.anchor_max_age_s = 3.0;  // the standstill ended 4 s before
  InertialModel m(o, sim.samples);
  m.setOrigin(sim.frame.originEcef());
  m.observeStatic(GpsTime{kT0 + 9'500'000'000}, sim.frame.originEcef(), 0.01);
  const int64_t t = kT0 + 14'000'000'000;
  const auto a = m.initInMotion(GpsTime{t}, sim.velocityEcef(t, 4.0), std::nullopt, 0.0);
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->tilt_sigma_deg, o.init_tilt_sigma_deg);
}

// Braking at a constant 1.2 m/s^2, level, no rotation: every second of IMU data is "stationary"
// (|f| differs from g by 0.07 m/s^2, within the detector's tolerance), but the vehicle moves.
TEST(InertialAlignment, AConstantAccelerationTheGnssSeesMovingAnchorsNothing) {
  imu::LocalLevelFrame frame{kOrigin};
  const Eigen::Vector3d g = frame.gravity(Eigen::Vector3d::Zero());
  const Eigen::Vector3d a_w(-1.2, 0.0, 0.0);  // heading east, slowing down
  imu::ImuSamples samples;
  for (int64_t t = kT0; t <= kT0 + 12'000'000'000; t += kStep) {
    imu::ImuSample s;
    s.stamp_ns = t;
    s.gyro_b = frame.omegaIe();
    s.accel_b = a_w - g;
    samples.push_back(s);
  }
  const int64_t t = kT0 + 10'000'000'000;
  const Eigen::Vector3d v_e = frame.R_w_e().transpose() * Eigen::Vector3d(6.0, 0.0, 0.0);
  const Eigen::Vector3d v_old = frame.R_w_e().transpose() * Eigen::Vector3d(7.2, 0.0, 0.0);
  auto align = [&](double gnss_speed) {
    InertialOptions o;
    InertialModel m(o, samples);
    m.setOrigin(frame.originEcef());
    for (int64_t ts = kT0 + 2'000'000'000; ts < t; ts += 100'000'000) m.observeStatic(GpsTime{ts}, frame.originEcef(), gnss_speed);
    const auto a = m.initInMotion(GpsTime{t}, v_e, v_old, 1.0);
    EXPECT_TRUE(a);
    return a.value_or(InertialInit{});
  };
  // The GNSS says 6-8 m/s: no anchor, TRIAD from the GNSS acceleration, level within a degree.
  const InertialInit moving = align(7.0);
  EXPECT_DOUBLE_EQ(moving.tilt_sigma_deg, InertialOptions{}.init_tilt_sigma_deg);
  EXPECT_LT(tiltErrorDeg(moving.q_w_b.toRotationMatrix(), Eigen::Matrix3d::Identity()), 1.0);
  // Taken as a standstill (what the IMU alone concludes), the braking becomes a 7 deg tilt.
  const InertialInit standing = align(0.0);
  EXPECT_DOUBLE_EQ(standing.tilt_sigma_deg, InertialOptions{}.anchor_tilt_sigma_deg);
  EXPECT_GT(tiltErrorDeg(standing.q_w_b.toRotationMatrix(), Eigen::Matrix3d::Identity()), 5.0);
}

// Before the alignment rtk-ins reports the body origin through the lever arm's vertical part, with
// the up axis from gravity: here an IMU mounted upside down (z towards the ground) and tilted.
TEST(InertialAlignment, LeverArmBeforeTheAlignmentTakesItsVerticalPartFromGravity) {
  imu::LocalLevelFrame frame{kOrigin};
  const Eigen::Vector3d g = frame.gravity(Eigen::Vector3d::Zero());
  const Eigen::Matrix3d R_w_b = imu::expSO3(Eigen::Vector3d(M_PI + 0.04, -0.03, 0.7));
  imu::ImuSamples samples;
  for (int64_t t = kT0; t <= kT0 + 3'000'000'000; t += kStep) {
    imu::ImuSample s;
    s.stamp_ns = t;
    s.gyro_b = R_w_b.transpose() * frame.omegaIe();
    s.accel_b = R_w_b.transpose() * (-g);
    samples.push_back(s);
  }
  InertialOptions o;
  o.lever_arm_b = Eigen::Vector3d(0.3, 0.1, -0.5);  // the antenna above the IMU in the z-down frame
  InertialModel m(o, samples);
  EXPECT_FALSE(m.levelLeverArmEcef(GpsTime{kT0 + 2'000'000'000}, nullptr));  // no local frame yet
  m.setOrigin(frame.originEcef());
  double h_var = -1.0;
  const auto l_e = m.levelLeverArmEcef(GpsTime{kT0 + 2'000'000'000}, &h_var);
  ASSERT_TRUE(l_e);
  const Eigen::Vector3d l_w = R_w_b * o.lever_arm_b;
  const Eigen::Vector3d got_w = frame.R_w_e() * *l_e;
  EXPECT_NEAR(got_w.z(), l_w.z(), 1e-6);
  EXPECT_GT(got_w.z(), 0.45);  // the antenna is above
  EXPECT_NEAR(got_w.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(h_var, l_w.head<2>().squaredNorm() / 2.0, 1e-6);
  EXPECT_FALSE(m.levelLeverArmEcef(GpsTime{kT0 + 10'000'000'000}, nullptr));  // past the IMU data
}
