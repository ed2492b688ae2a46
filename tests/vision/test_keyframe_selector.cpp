#include <gtest/gtest.h>

#include "vision/keyframe_selector.h"

using namespace canyon::vision;

namespace {
std::vector<Track> tracks(int n, double dx, uint64_t first_id = 0) {
  std::vector<Track> v;
  for (int i = 0; i < n; ++i) {
    Track t;
    t.id = first_id + static_cast<uint64_t>(i);
    t.xn = Eigen::Vector2d(0.01 * i + dx, 0.0);
    v.push_back(t);
  }
  return v;
}
constexpr int64_t kMs = 1'000'000;
}  // namespace

TEST(KeyframeSelector, ParallaxCountAndTime) {
  KeyframeOptions o;
  o.min_parallax_px = 10;
  o.max_interval_s = 1.0;
  o.min_tracked = 20;
  KeyframeSelector ks(o);
  EXPECT_EQ(ks.update(0, tracks(100, 0.0), 500).reason, KeyframeReason::kFirst);
  const auto d = ks.update(100 * kMs, tracks(100, 0.01), 500);  // 5 px
  EXPECT_FALSE(d.keyframe);
  EXPECT_NEAR(d.parallax_px, 5.0, 1e-9);
  EXPECT_EQ(d.tracked, 100);
  EXPECT_EQ(ks.update(200 * kMs, tracks(100, 0.025), 500).reason, KeyframeReason::kParallax);
  EXPECT_EQ(ks.update(300 * kMs, tracks(100, 0.025), 500).reason, KeyframeReason::kNone);
  EXPECT_EQ(ks.update(1300 * kMs, tracks(100, 0.025), 500).reason, KeyframeReason::kTime);
  auto mixed = tracks(40, 0.025);  // 40 of the keyframe's 100 and 60 new ones
  const auto fresh = tracks(60, 0.0, 1000);
  mixed.insert(mixed.end(), fresh.begin(), fresh.end());
  EXPECT_EQ(ks.update(1400 * kMs, mixed, 500).reason, KeyframeReason::kTrackRatio);
  EXPECT_EQ(ks.update(1500 * kMs, tracks(15, 0.025), 500).reason, KeyframeReason::kTrackCount);
}

TEST(KeyframeSelector, MinimumInterval) {
  KeyframeOptions o;
  o.min_interval_s = 0.2;
  KeyframeSelector ks(o);
  ks.update(0, tracks(100, 0.0), 500);
  EXPECT_FALSE(ks.update(100 * kMs, tracks(10, 0.5), 500).keyframe);
  EXPECT_TRUE(ks.update(250 * kMs, tracks(10, 0.5), 500).keyframe);
}

TEST(KeyframeSelector, RotationIsCompensated) {
  KeyframeSelector ks;
  ks.update(0, tracks(100, 0.0), 500);
  // A pure 3 degree yaw moves every feature by about 26 px, but gives no parallax.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Track> rotated = tracks(100, 0.0);
  for (Track& t : rotated) {
    const Eigen::Vector3d b = R * t.xn.homogeneous();
    t.xn = b.head<2>() / b.z();
  }
  EXPECT_LT(ks.update(50 * kMs, rotated, 500, R).parallax_px, 1e-6);
  EXPECT_TRUE(ks.update(60 * kMs, rotated, 500).keyframe);
}
