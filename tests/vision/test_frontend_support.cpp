// Region support: a candidate among mostly flagged features of its region is flagged when its
// residual reaches region_support_ratio of its limit (FrontendOptions::region_support_*).
#include <gtest/gtest.h>

#include "vision/frontend.h"

using namespace canyon::vision;

namespace {

// A feature of `region` with a two-frame motion residual of `share` of its 2 px limit.
FrameFeature feature(uint8_t region, FeatureClass cls, double share) {
  FrameFeature f;
  f.region = region;
  f.decision.cls = cls;
  f.decision.motion_limit_px = 2.0;
  f.decision.motion_px = 2.0 * share;
  return f;
}

constexpr FeatureClass kDyn = FeatureClass::kDynamic, kKept = FeatureClass::kCandidateKept;

}  // namespace

TEST(FrontendRegionSupport, FlagsNearLimitCandidatesOfAMovingRegion) {
  std::vector<FrameFeature> f = {
      feature(1, kDyn, 1.5), feature(1, kDyn, 2.0), feature(1, kDyn, 1.2),
      feature(1, kKept, 0.6),  // 3 of its 4 peers flagged, 0.6 of its limit: flagged
      feature(1, kKept, 0.3),  // too far under its limit: kept
      feature(2, kDyn, 1.5), feature(2, kKept, 0.2), feature(2, kKept, 0.2),
      feature(2, kKept, 0.9),  // 1 of 3 peers flagged: kept
      feature(3, kDyn, 1.5), feature(3, kDyn, 1.5),
      feature(3, kKept, 0.9),  // 2 peers only: kept
      feature(0, kKept, 0.9),  // outside every region (scene): never
  };
  const FrontendOptions o;
  const std::vector<std::size_t> flagged = applyRegionSupport(f, o);
  ASSERT_EQ(flagged, (std::vector<std::size_t>{3}));
  EXPECT_EQ(f[3].cls(), kDyn);
  EXPECT_TRUE(f[3].region_supported);
  EXPECT_EQ(f[4].cls(), kKept);
  EXPECT_EQ(f[8].cls(), kKept);
  EXPECT_EQ(f[11].cls(), kKept);
  EXPECT_EQ(f[12].cls(), kKept);
}

TEST(FrontendRegionSupport, OffAtRatioZeroAndReadsTheLongBaseline) {
  std::vector<FrameFeature> f = {feature(1, kDyn, 1.5), feature(1, kDyn, 1.5), feature(1, kDyn, 1.5),
                                 feature(1, kKept, 0.1)};
  // The long baseline's residual counts as well: 0.7 of its limit.
  f[3].decision.baseline.motion_limit_px = 6.0;
  f[3].decision.baseline.motion_px = 4.2;
  FrontendOptions o;
  o.region_support_ratio = 0.0;
  EXPECT_TRUE(applyRegionSupport(f, o).empty());
  EXPECT_EQ(f[3].cls(), kKept);
  o.region_support_ratio = 0.5;
  EXPECT_EQ(applyRegionSupport(f, o), (std::vector<std::size_t>{3}));
  EXPECT_EQ(f[3].cls(), kDyn);
}
