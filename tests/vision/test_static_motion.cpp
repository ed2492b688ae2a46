#include <gtest/gtest.h>

#include <random>

#include "vision/dynamic_filter.h"
#include "vision/static_motion.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

const CameraModel kCam(752, 480, 460, 460, 376, 240, DistortionModel::kNone, {});

// Static points seen before and after a camera motion T_c1_c0, with stereo points in c0.
struct Points {
  std::mt19937 rng{7};
  std::vector<FilterFeature> f;
  void add(int n, double z_lo, double z_hi, const Eigen::Isometry3d& T, uint8_t region) {
    std::uniform_real_distribution<double> ux(-8.0, 8.0), uy(-3.0, 2.0), uz(z_lo, z_hi);
    std::normal_distribution<double> px(0.0, 0.15 / kCam.fx());
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p0(ux(rng) * uz(rng) / 30.0, uy(rng), uz(rng));
      if (p0.z() < z_lo) continue;
      FilterFeature q;
      q.id = f.size();
      q.has_prev = true;
      q.region = region;
      q.xn_prev = p0.head<2>() / p0.z() + Eigen::Vector2d(px(rng), px(rng));
      const Eigen::Vector3d p1 = T * p0;
      q.xn_cur = p1.head<2>() / p1.z() + Eigen::Vector2d(px(rng), px(rng));
      q.p_prev_c = p0;
      q.depth_sigma_m = p0.z() * p0.z() * 0.2 / (460 * 0.11);
      f.push_back(q);
    }
  }
};

Eigen::Isometry3d motion(double yaw_deg, const Eigen::Vector3d& c) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = -T.linear() * c;  // camera centre moves to c
  return T;
}

}  // namespace

TEST(StaticMotion, RecoversTheCameraMotionFromStaticStereoPoints) {
  const Eigen::Isometry3d T = motion(1.0, {0.05, 0.0, 1.0});
  Points s;
  s.add(80, 5.0, 40.0, T, 0);
  for (int i = 0; i < 10; ++i) s.f[static_cast<std::size_t>(i)].xn_cur += Eigen::Vector2d(0.02, -0.01);  // outliers
  std::vector<std::size_t> all(s.f.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto m = estimateStaticMotion(s.f, all, 1.0 / 460, 0.995, 10);
  ASSERT_TRUE(m.has_value());
  EXPECT_LT((m->T_c1_c0.translation() - T.translation()).norm(), 0.03);
  EXPECT_LT(Eigen::AngleAxisd(m->T_c1_c0.linear() * T.linear().transpose()).angle() * 180.0 / M_PI, 0.05);
  EXPECT_LE(m->inliers, static_cast<int>(s.f.size()) - 10);  // the shifted ones are outliers
  const std::vector<std::size_t> few(all.begin(), all.begin() + 5);
  EXPECT_FALSE(estimateStaticMotion(s.f, few, 1.0 / 460, 0.995, 10).has_value());
}

TEST(DynamicFilter, KnownMotionReplacesTheEstimateAndDecidesNearObjects) {
  // Far static points only (25-35 m) and a parked car 4-6 m away (a candidate region). With
  // the true motion the car keeps its features; with a motion that trades 0.3 m of sideways
  // translation for the rotation that hides it at 30 m -- what a PnP on far points alone can
  // return -- the car's features fail the reprojection test (docs/vision.md).
  const Eigen::Isometry3d T = motion(0.5, {0.0, 0.0, 1.0});
  Points s;
  s.add(60, 25.0, 35.0, T, 0);
  const std::size_t car = s.f.size();
  s.add(20, 4.0, 6.0, T, 1);
  const DynamicFilter filter(kCam);
  auto kept = [&](const FilterResult& r) {
    int n = 0;
    for (std::size_t i = car; i < s.f.size(); ++i) n += r.decisions[i].cls == FeatureClass::kCandidateKept;
    return n;
  };
  const FilterResult good = filter.apply(s.f, T);
  ASSERT_NE(good.model, MotionModel::kNone);  // homography here: H fits the far points
  EXPECT_TRUE(good.pnp_ok);
  for (std::size_t i = car; i < s.f.size(); ++i) EXPECT_EQ(good.decisions[i].motion_test, MotionTest::kReprojection);
  EXPECT_TRUE(good.T_c1_c0.isApprox(T));
  EXPECT_EQ(kept(good), static_cast<int>(s.f.size() - car));

  Eigen::Isometry3d traded = T;
  traded.translation().x() += 0.3;
  traded.linear() = Eigen::AngleAxisd(-0.3 / 30.0, Eigen::Vector3d::UnitY()).toRotationMatrix() * T.linear();
  const FilterResult bad = filter.apply(s.f, traded);
  EXPECT_TRUE(bad.T_c1_c0.isApprox(traded));
  EXPECT_LE(kept(bad), static_cast<int>(s.f.size() - car) / 5);
}
