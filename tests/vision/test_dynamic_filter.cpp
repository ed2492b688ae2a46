#include <gtest/gtest.h>

#include <random>

#include "vision/dynamic_filter.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

const CameraModel kCam(752, 480, 460, 460, 376, 240, DistortionModel::kNone, {});

// A simulated frame pair: features seen by a camera moving by T_c1_c0, some on objects that
// move by their own displacement (in the previous camera frame) between the frames.
struct Scene {
  std::mt19937 rng{42};
  double pixel_noise = 0.15;  // px
  std::vector<FilterFeature> features;

  Eigen::Vector2d observe(const Eigen::Vector3d& p) {
    std::normal_distribution<double> n(0.0, pixel_noise / kCam.fx());
    return p.head<2>() / p.z() + Eigen::Vector2d(n(rng), n(rng));
  }
  /// Adds n points in a box; region: their mask label; v: object motion in c0, m per frame.
  void add(int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Isometry3d& T_c1_c0,
           uint8_t region, const Eigen::Vector3d& v, bool stereo = true) {
    std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z());
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p0(ux(rng), uy(rng), uz(rng));
      FilterFeature f;
      f.id = features.size();
      f.has_prev = true;
      f.region = region;
      f.xn_prev = observe(p0);
      f.xn_cur = observe(T_c1_c0 * (p0 + v));
      if (stereo) {
        f.depth_sigma_m = p0.z() * p0.z() * 0.3 / (460 * 0.5);  // 0.3 px disparity noise, 0.5 m baseline
        std::normal_distribution<double> dz(0.0, f.depth_sigma_m);
        f.p_prev_c = p0 * (1.0 + dz(rng) / p0.z());
      }
      features.push_back(f);
    }
  }
};

Eigen::Isometry3d forwardMotion() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // the camera moves 1 m forward, yaws 1 deg
  T.linear() = Eigen::AngleAxisd(1.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = -T.linear() * Eigen::Vector3d(0.05, 0.0, 1.0);  // p_c1 = R (p_c0 - c)
  return T;
}

int countIf(const FilterResult& r, std::size_t begin, std::size_t end, FeatureClass c) {
  int n = 0;
  for (std::size_t i = begin; i < end; ++i) n += r.decisions[i].cls == c;
  return n;
}

}  // namespace

TEST(DynamicFilter, MovingCameraDualValidation) {
  Scene s;
  const Eigen::Isometry3d T = forwardMotion();
  s.add(150, {-12, -3, 6}, {12, 1.5, 40}, T, 0, Eigen::Vector3d::Zero());     // static scene [0,150)
  s.add(20, {2, 0, 9}, {4, 1.5, 12}, T, 1, Eigen::Vector3d::Zero());          // parked car   [150,170)
  s.add(20, {-3, 0, 10}, {-1, 1.5, 14}, T, 2, {0.0, 0.25, 0.0});             // crossing: across the lines [170,190)
  s.add(20, {2.5, 0, 10}, {4, 1.5, 14}, T, 3, {0.05, 0.0, 1.0});            // car in the next lane at our speed [190,210)
  s.add(5, {-12, -3, 6}, {12, 1.5, 40}, T, 0, {0.0, 0.3, 0.0});              // undetected movers [210,215)
  const DynamicFilter f(kCam);
  const FilterResult r = f.apply(s.features);
  ASSERT_EQ(r.model, MotionModel::kEpipolar);
  ASSERT_TRUE(r.pnp_ok);
  EXPECT_LT((r.T_c1_c0.translation() - T.translation()).norm(), 0.05);
  EXPECT_GE(countIf(r, 0, 150, FeatureClass::kStatic), 145);
  EXPECT_EQ(countIf(r, 150, 170, FeatureClass::kCandidateKept), 20);
  EXPECT_EQ(countIf(r, 170, 190, FeatureClass::kDynamic), 20);
  // Moving along the epipolar lines: the epipolar test passes, the motion test must not.
  int along_epipolar_ok = 0;
  for (std::size_t i = 190; i < 210; ++i) along_epipolar_ok += !r.decisions[i].epipolar_failed;
  EXPECT_GE(along_epipolar_ok, 15);
  EXPECT_EQ(countIf(r, 190, 210, FeatureClass::kDynamic), 20);
  for (std::size_t i = 190; i < 210; ++i) EXPECT_EQ(r.decisions[i].motion_test, MotionTest::kReprojection);
  EXPECT_EQ(countIf(r, 210, 215, FeatureClass::kOutlier), 5);
  EXPECT_NE(r.decisions[180].reason().find("dynamic"), std::string::npos);
}

TEST(DynamicFilter, CheiralityWithoutStereo) {
  // Mono: the motion test falls back to the depth signs along the epipolar line. An object
  // coming towards the camera faster than the camera moves gives negative depth.
  Scene s;
  const Eigen::Isometry3d T = forwardMotion();
  s.add(150, {-12, -3, 6}, {12, 1.5, 40}, T, 0, Eigen::Vector3d::Zero(), false);
  s.add(20, {-4, 0, 10}, {-2, 1.5, 14}, T, 1, {0.0, 0.0, 2.5}, false);  // flow reversed: Z0 < 0
  s.add(20, {2, 0, 9}, {4, 1.5, 12}, T, 2, Eigen::Vector3d::Zero(), false);
  const FilterResult r = DynamicFilter(kCam).apply(s.features);
  ASSERT_EQ(r.model, MotionModel::kEpipolar);
  EXPECT_FALSE(r.pnp_ok);
  EXPECT_GE(countIf(r, 150, 170, FeatureClass::kDynamic), 18);
  EXPECT_GE(countIf(r, 170, 190, FeatureClass::kCandidateKept), 19);
  EXPECT_EQ(r.decisions[155].motion_test, MotionTest::kCheirality);
}

TEST(DynamicFilter, StaticCameraUsesFlowMagnitude) {
  Scene s;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  s.add(100, {-10, -3, 8}, {10, 2, 30}, I, 0, Eigen::Vector3d::Zero());
  s.add(15, {1, 0, 10}, {2, 1.7, 11}, I, 1, {0.05, 0.0, 0.0});   // walking: ~2 px per frame
  s.add(15, {-3, 0, 10}, {-2, 1.7, 11}, I, 2, Eigen::Vector3d::Zero());  // standing person
  s.add(4, {-10, -3, 8}, {10, 2, 12}, I, 0, {0.08, 0.0, 0.0});  // undetected walker
  const FilterResult r = DynamicFilter(kCam).apply(s.features);
  ASSERT_EQ(r.model, MotionModel::kZeroFlow);
  EXPECT_GE(countIf(r, 0, 100, FeatureClass::kStatic), 99);
  EXPECT_EQ(countIf(r, 100, 115, FeatureClass::kDynamic), 15);
  EXPECT_EQ(countIf(r, 115, 130, FeatureClass::kCandidateKept), 15);
  EXPECT_EQ(countIf(r, 130, 134, FeatureClass::kOutlier), 4);
  EXPECT_TRUE(std::isnan(r.decisions[105].epipolar_px));  // no epipolar test without motion
  EXPECT_EQ(r.decisions[105].motion_test, MotionTest::kFlow);
}

TEST(DynamicFilter, PureRotationUsesHomography) {
  Scene s;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  s.add(120, {-10, -3, 5}, {10, 2, 30}, T, 0, Eigen::Vector3d::Zero());
  s.add(15, {1, 0, 10}, {2, 1.7, 11}, T, 1, {0.0, 0.1, 0.0});
  s.add(15, {-3, 0, 10}, {-2, 1.7, 11}, T, 2, Eigen::Vector3d::Zero());
  const FilterResult r = DynamicFilter(kCam).apply(s.features);
  ASSERT_EQ(r.model, MotionModel::kHomography);
  EXPECT_GE(countIf(r, 0, 120, FeatureClass::kStatic), 118);
  EXPECT_EQ(countIf(r, 120, 135, FeatureClass::kDynamic), 15);
  EXPECT_EQ(countIf(r, 135, 150, FeatureClass::kCandidateKept), 15);
}

TEST(DynamicFilter, TooFewStaticFeaturesLeavesUnverified) {
  Scene s;
  const Eigen::Isometry3d T = forwardMotion();
  s.add(5, {-10, -3, 8}, {10, 2, 30}, T, 0, Eigen::Vector3d::Zero());
  s.add(30, {-4, -1, 6}, {4, 1.5, 9}, T, 1, Eigen::Vector3d::Zero());  // a bus filling the view
  FilterFeature fresh;
  fresh.id = 99;
  s.features.push_back(fresh);  // no previous position
  const FilterResult r = DynamicFilter(kCam).apply(s.features);
  EXPECT_EQ(r.model, MotionModel::kNone);
  EXPECT_EQ(r.count(FeatureClass::kUnverified), 35);
  EXPECT_EQ(r.decisions.back().cls, FeatureClass::kNew);
  EXPECT_FALSE(usable(FeatureClass::kUnverified));
}

TEST(DynamicFilter, NoiseFloorScalesLimitsWithTheStaticSpread) {
  // The same scene with 4x the tracking noise (a long baseline): fixed limits flag the
  // standing object and static features; limits from the static spread keep them, and a
  // mover well above the noise is still caught.
  Scene s;
  s.pixel_noise = 0.6;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  s.add(150, {-10, -3, 8}, {10, 2, 30}, I, 0, Eigen::Vector3d::Zero());
  s.add(20, {-3, 0, 10}, {-2, 1.7, 11}, I, 1, Eigen::Vector3d::Zero());  // standing
  s.add(20, {1, 0, 10}, {2, 1.7, 11}, I, 2, {0.12, 0.0, 0.0});           // walking, ~5.5 px
  DynamicFilterOptions o;
  o.zero_flow_px = 2.0;  // this much noise is not camera motion
  const FilterResult fixed = DynamicFilter(kCam, o).apply(s.features);
  ASSERT_EQ(fixed.model, MotionModel::kZeroFlow);
  o.noise_sigmas = 3.0;
  const FilterResult adaptive = DynamicFilter(kCam, o).apply(s.features);
  ASSERT_EQ(adaptive.model, MotionModel::kZeroFlow);
  // sigma of each axis is 0.6 * sqrt(2) (noise in both frames): the estimate must be close.
  EXPECT_NEAR(adaptive.sigma_motion_px, 0.6 * std::sqrt(2.0), 0.2);
  EXPECT_LT(countIf(fixed, 150, 170, FeatureClass::kCandidateKept), 20);
  EXPECT_GE(countIf(adaptive, 150, 170, FeatureClass::kCandidateKept), 19);
  EXPECT_GE(countIf(adaptive, 0, 150, FeatureClass::kStatic), 147);
  EXPECT_EQ(countIf(adaptive, 170, 190, FeatureClass::kDynamic), 20);
  EXPECT_GT(adaptive.decisions[160].motion_limit_px, 3.0 * 0.6 * std::sqrt(2.0) - 0.5);
}

TEST(DynamicFilter, CombineBaselineRecordsAndDecides) {
  FeatureDecision near;  // passed on two frames
  near.region = 3;
  near.cls = FeatureClass::kCandidateKept;
  FeatureDecision far;
  far.region = 3;
  far.cls = FeatureClass::kDynamic;
  far.motion_test = MotionTest::kReprojection;
  far.motion_px = 6.0;
  far.motion_limit_px = 2.5;
  far.motion_failed = true;
  far.epipolar_px = 0.4;
  far.epipolar_limit_px = 1.0;
  far.epipolar_decides = false;  // as DynamicFilter records it where the reprojection test ran
  FeatureDecision d = near;
  combineBaseline(d, far, MotionModel::kEpipolar, 5);
  EXPECT_EQ(d.cls, FeatureClass::kDynamic);
  EXPECT_EQ(d.baseline.frames, 5);
  EXPECT_TRUE(d.anyFailed());
  EXPECT_NE(d.reason().find("over 5 frames (epipolar)"), std::string::npos) << d.reason();
  EXPECT_NE(d.reason().find("reprojection 6.00 px, limit 2.50 (failed)"), std::string::npos) << d.reason();
  // With a reprojection test the long-baseline epipolar distance is recorded, not decisive.
  far.motion_failed = false;
  far.epipolar_px = 3.0;
  far.epipolar_failed = true;
  d = near;
  combineBaseline(d, far, MotionModel::kEpipolar, 5);
  EXPECT_EQ(d.cls, FeatureClass::kCandidateKept);
  EXPECT_TRUE(d.baseline.epipolar_failed);
  // Without one (mono) it decides.
  far.motion_test = MotionTest::kCheirality;
  far.epipolar_decides = true;
  d = near;
  combineBaseline(d, far, MotionModel::kEpipolar, 5);
  EXPECT_EQ(d.cls, FeatureClass::kDynamic);
  // Outside regions the class stays; an unverified candidate takes the long-baseline class.
  d = near;
  d.region = 0;
  d.cls = FeatureClass::kStatic;
  combineBaseline(d, far, MotionModel::kEpipolar, 5);
  EXPECT_EQ(d.cls, FeatureClass::kStatic);
  EXPECT_EQ(d.baseline.frames, 5);
  d = near;
  d.cls = FeatureClass::kUnverified;
  far.cls = FeatureClass::kCandidateKept;
  combineBaseline(d, far, MotionModel::kEpipolar, 5);
  EXPECT_EQ(d.cls, FeatureClass::kCandidateKept);
}

namespace {
// Features with stereo points in both frames: n points in a box, moving by v (previous
// camera frame) while the camera moves by T; prev_depth_scale multiplies the previous depth
// (a wrong stereo match).
void addBothStereo(Scene& s, int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Isometry3d& T,
                   uint8_t region, const Eigen::Vector3d& v, double prev_depth_scale = 1.0) {
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z());
  std::normal_distribution<double> unit(0.0, 1.0);
  auto sigma = [](double z) { return z * z * 0.3 / (460 * 0.5); };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p0(ux(s.rng), uy(s.rng), uz(s.rng)), p1 = T * (p0 + v);
    FilterFeature f;
    f.id = s.features.size();
    f.has_prev = true;
    f.region = region;
    f.xn_prev = s.observe(p0);
    f.xn_cur = s.observe(p1);
    f.depth_sigma_m = sigma(p0.z());
    f.p_prev_c = p0 * (prev_depth_scale + unit(s.rng) * f.depth_sigma_m / p0.z());
    f.depth_sigma_cur_m = sigma(p1.z());
    f.p_cur_c = p1 * (1.0 + unit(s.rng) * f.depth_sigma_cur_m / p1.z());
    s.features.push_back(f);
  }
}
}  // namespace

TEST(DynamicFilter, ReprojectionBothWaysForgivesOneBadDisparity) {
  // A parked car whose previous stereo depths are all 30 % too far (a wrong stereo match on
  // each): the forward test fails, the current stereo points moved back pass. A car driving in
  // the next lane at our speed fails both directions.
  Scene s;
  const Eigen::Isometry3d T = forwardMotion();
  addBothStereo(s, 150, {-12, -3, 6}, {12, 1.5, 40}, T, 0, Eigen::Vector3d::Zero());
  addBothStereo(s, 20, {2, 0, 9}, {4, 1.5, 12}, T, 1, Eigen::Vector3d::Zero(), 1.3);  // parked [150,170)
  addBothStereo(s, 20, {2.5, 0, 10}, {4, 1.5, 14}, T, 2, {0.05, 0.0, 1.0});           // along the lines [170,190)
  DynamicFilterOptions one_way;
  one_way.reprojection_both_ways = false;
  const FilterResult r1 = DynamicFilter(kCam, one_way).apply(s.features);
  const FilterResult r2 = DynamicFilter(kCam).apply(s.features);
  ASSERT_EQ(r2.model, MotionModel::kEpipolar);
  ASSERT_TRUE(r2.pnp_ok);
  EXPECT_LE(countIf(r1, 150, 170, FeatureClass::kCandidateKept), 10);  // the bad depths fail forward
  EXPECT_EQ(countIf(r2, 150, 170, FeatureClass::kCandidateKept), 20);
  EXPECT_EQ(countIf(r2, 170, 190, FeatureClass::kDynamic), 20);
  EXPECT_GE(countIf(r2, 0, 150, FeatureClass::kStatic), 145);
}

TEST(DynamicFilter, DepthAllowanceOnlyAlongTheEpipolarLine) {
  // A long baseline (4 m forward) and far objects (45-55 m, 12-20 m to the left) seen with a
  // short stereo baseline (0.11 m: depth sigma ~30 %): one sigma of depth shifts the prediction
  // by ~3 px ALONG the epipolar line. A pedestrian crossing by 0.5 m (5 px, across the line)
  // stays inside the isotropic allowance (2 px + 2 shifts) and, where the reprojection test
  // decides, would be kept; the anisotropic one allows the depth noise along the line only.
  Scene s;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(1.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = -T.linear() * Eigen::Vector3d(0.0, 0.0, 4.0);
  s.add(150, {-12, -3, 6}, {12, 1.5, 30}, T, 0, Eigen::Vector3d::Zero());
  auto addFar = [&](uint8_t region, const Eigen::Vector3d& v) {
    std::uniform_real_distribution<double> ux(-20, -12), uy(0, 1.5), uz(45, 55);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d p0(ux(s.rng), uy(s.rng), uz(s.rng));
      FilterFeature f;
      f.id = s.features.size();
      f.has_prev = true;
      f.region = region;
      f.xn_prev = s.observe(p0);
      f.xn_cur = s.observe(T * (p0 + v));
      f.depth_sigma_m = p0.z() * p0.z() * 0.3 / (460 * 0.11);
      f.p_prev_c = p0 * (1.0 + 0.5 * unit(s.rng) * f.depth_sigma_m / p0.z());
      s.features.push_back(f);
    }
  };
  addFar(1, {0.0, 0.5, 0.0});          // crossing far away [150,170)
  addFar(2, Eigen::Vector3d::Zero());  // standing far away [170,190)
  DynamicFilterOptions iso;
  iso.reprojection_anisotropic = false;
  const FilterResult ri = DynamicFilter(kCam, iso).apply(s.features);
  const FilterResult ra = DynamicFilter(kCam).apply(s.features);
  ASSERT_EQ(ra.model, MotionModel::kEpipolar);
  ASSERT_TRUE(ra.pnp_ok);
  EXPECT_LE(countIf(ri, 150, 170, FeatureClass::kDynamic), 10);
  EXPECT_GE(countIf(ra, 150, 170, FeatureClass::kDynamic), 18);
  EXPECT_GE(countIf(ra, 170, 190, FeatureClass::kCandidateKept), 19);
  for (std::size_t i = 150; i < 170; ++i) {
    const FeatureDecision& d = ra.decisions[i];
    EXPECT_EQ(d.motion_test, MotionTest::kReprojection);
    EXPECT_GT(d.depth_shift_px, 1.5) << d.reason();
  }
}

TEST(DynamicFilter, ObjectLevelTestPoolsTheResidualsOfOneRegion) {
  // The camera stands; a far car (40-45 m) drives 0.05 m per frame across: 0.5-0.6 px of flow on
  // each feature, below the 1.25 px limit, but the same way on all 20 of them.
  Scene s;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  s.add(150, {-12, -3, 6}, {12, 1.5, 40}, I, 0, Eigen::Vector3d::Zero());   // static scene [0,150)
  s.add(20, {2, 0, 8}, {4, 1.5, 12}, I, 1, Eigen::Vector3d::Zero());        // parked car   [150,170)
  s.add(20, {-3, 0, 40}, {-1, 1.5, 45}, I, 2, {0.05, 0.0, 0.0});           // far mover    [170,190)
  // A box detector's region: 12 background corners and 8 on a slow mover.
  s.add(12, {5, -2, 30}, {8, 1.5, 40}, I, 3, Eigen::Vector3d::Zero());      // [190,202)
  s.add(8, {5, 0, 40}, {8, 1.5, 45}, I, 3, {0.05, 0.0, 0.0});              // [202,210)
  DynamicFilterOptions o;
  const DynamicFilter f(kCam, o);
  FilterResult r = f.apply(s.features);
  ASSERT_EQ(r.model, MotionModel::kZeroFlow);
  EXPECT_EQ(countIf(r, 170, 190, FeatureClass::kCandidateKept), 20);  // each passes alone
  for (std::size_t i = 170; i < 190; ++i) {
    const FeatureDecision& d = r.decisions[i];
    ASSERT_TRUE(d.motion_z.allFinite());
    EXPECT_NEAR(d.motion_z.norm(), d.motion_px / d.motion_limit_px, 1e-9);
  }
  objectLevelTest(r.decisions, o);  // switched off: nothing changes
  EXPECT_EQ(countIf(r, 170, 190, FeatureClass::kCandidateKept), 20);

  o.object_test = true;
  objectLevelTest(r.decisions, o);
  // Flagged: the features whose residual points the object's way (noise may turn one or two).
  EXPECT_GE(countIf(r, 170, 190, FeatureClass::kDynamic), 18);
  int flagged = 170;
  while (!r.decisions[flagged].object_failed && flagged < 189) ++flagged;
  EXPECT_NE(r.decisions[flagged].reason().find("object test failed"), std::string::npos);
  EXPECT_EQ(countIf(r, 150, 170, FeatureClass::kCandidateKept), 20);  // the parked car keeps all
  EXPECT_EQ(countIf(r, 0, 150, FeatureClass::kStatic), countIf(f.apply(s.features), 0, 150, FeatureClass::kStatic));
  // The box: its background does not move with the mover, so the region does not agree and
  // the test abstains rather than flag the background.
  EXPECT_EQ(countIf(r, 190, 202, FeatureClass::kDynamic), 0);
  // Too few features: no pooled decision.
  o.object_min_features = 21;
  FilterResult r2 = f.apply(s.features);
  objectLevelTest(r2.decisions, o);
  EXPECT_EQ(countIf(r2, 170, 190, FeatureClass::kCandidateKept), 20);
}
