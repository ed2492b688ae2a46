// Static alignment and stationarity detection on synthetic data.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "imu/earth_model.h"
#include "imu/static_alignment.h"
#include "imu_test_trajectory.h"

using namespace canyon::imu;
using canyon::kDeg;
using canyon::imu::test::kOrigin;
using canyon::imu::test::kT0;
using canyon::imu::test::TruthTrajectory;

namespace {

Eigen::Matrix3d rotZYX(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// 10 s static, 10 s of motion (oscillating rates and forces), 10 s static; 100 Hz, noisy, biased.
ImuSamples scenario(const Eigen::Matrix3d& R_w_b, const ImuBias& bias, uint64_t seed) {
  const LocalLevelFrame frame(kOrigin);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  ImuSamples s;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.01;
    ImuSample x;
    x.stamp_ns = kT0 + k * 10'000'000LL;
    x.gyro_b = R_w_b.transpose() * frame.omegaIe() + bias.gyro;
    x.accel_b = -R_w_b.transpose() * frame.gravity(Eigen::Vector3d::Zero()) + bias.accel;
    if (t >= 10.0 && t < 20.0) {
      x.gyro_b += Eigen::Vector3d(0.3 * std::sin(2.0 * t), 0.2 * std::cos(3.0 * t), 0.5 * std::sin(1.3 * t));
      x.accel_b += Eigen::Vector3d(1.5 * std::sin(2.5 * t), 0.8 * std::cos(1.7 * t), 0.4 * std::sin(3.1 * t));
    }
    for (int a = 0; a < 3; ++a) {
      x.gyro_b(a) += 1e-3 * n01(rng);
      x.accel_b(a) += 1e-2 * n01(rng);
    }
    s.push_back(x);
  }
  return s;
}

}  // namespace

TEST(StaticAlignment, RecoversRollPitchAndGyroBias) {
  const double roll = 3.0 * kDeg, pitch = -2.0 * kDeg, yaw = 40.0 * kDeg;
  const ImuBias bias{Eigen::Vector3d(2e-3, -1e-3, 5e-4), Eigen::Vector3d::Zero()};
  const ImuSamples s = scenario(rotZYX(yaw, pitch, roll), bias, 7);
  AlignmentOptions opt;
  opt.latitude = kOrigin.lat;
  opt.yaw = yaw;
  const auto a = alignStatic(s, 0, 1000, opt);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->roll, roll, 0.01 * kDeg);
  EXPECT_NEAR(a->pitch, pitch, 0.01 * kDeg);
  EXPECT_LT((a->gyro_bias - bias.gyro).norm(), 1e-4);  // noise 1e-3 / sqrt(1000) per axis
  EXPECT_NEAR(a->accel_norm, normalGravity(kOrigin.lat, kOrigin.h), 1e-3);
  // Without yaw only the vertical Earth rate goes; the horizontal part stays, within its bound.
  AlignmentOptions no_yaw;
  no_yaw.latitude = kOrigin.lat;
  const auto b = alignStatic(s, 0, 1000, no_yaw);
  ASSERT_TRUE(b);
  EXPECT_LT((b->gyro_bias - bias.gyro).norm(), b->earth_rate_residual_bound + 1e-4);
  EXPECT_FALSE(alignStatic(s, 0, 1));
}

TEST(StationarityDetector, FindsTheTwoStaticSegments) {
  const ImuSamples s = scenario(rotZYX(0.3, 0.01, -0.02), {}, 11);
  const auto iv = detectStationary(s);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_LT(TruthTrajectory::seconds(iv[0].start_ns), 0.01);
  EXPECT_NEAR(TruthTrajectory::seconds(iv[0].end_ns), 10.0, 0.6);
  EXPECT_NEAR(TruthTrajectory::seconds(iv[1].start_ns), 20.0, 0.6);
  EXPECT_GT(TruthTrajectory::seconds(iv[1].end_ns), 29.9);
  EXPECT_TRUE(detectStationary(ImuSamples{}).empty());
}
