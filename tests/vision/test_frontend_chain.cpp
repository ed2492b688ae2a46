// The long-baseline camera motion is the chain of the two-frame motions
// (FrontendOptions::baseline_chain; frontend.h, docs/vision.md).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/frontend.h"
#include "frontend_test_scene.h"

using namespace canyon;
using namespace canyon::vision;
using namespace canyon::vision::test;

namespace {

constexpr double kStep = 0.05, kBaseline = 0.1;  // m of sideways motion per frame; stereo baseline, m

// Two fronto-parallel planes: the near one (5 m) covers the left part, the far one (10 m)
// the rest; the camera moves kStep to the right per frame. render(i) is the left image of
// frame i; the right camera, kBaseline further right, sees render(i + kBaseline / kStep).
cv::Mat render(double frames) {
  static const cv::Mat near = texture({640, 240}, 41), far = texture({640, 240}, 42);
  auto shifted = [](const cv::Mat& t, double dx) {
    cv::Mat out;
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx - 160, 0, 1, 0);
    cv::warpAffine(t, out, M, cv::Size(320, 240), cv::INTER_LINEAR);
    return out;
  };
  const double dn = -300.0 * kStep * frames / 5.0, df = -300.0 * kStep * frames / 10.0;
  cv::Mat img = shifted(far, df);
  const int edge = static_cast<int>(std::lround(150 + dn));
  shifted(near, dn).colRange(0, edge).copyTo(img.colRange(0, edge));
  return img;
}

}  // namespace

TEST(FrontendChain, LongBaselineMotionIsTheChainOfTwoFrameMotions) {
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  T_c0_c1.translation().x() = kBaseline;
  FrontendOptions o;
  o.baseline_frames = 5;
  Frontend fe(kCam, kCam, T_c0_c1, o);
  int checked = 0, kept = 0, candidates = 0;
  for (int i = 0; i < 8; ++i) {
    StereoFrame f;
    f.index = static_cast<std::size_t>(i);
    f.stamp_ns = i * 100'000'000LL;
    f.left = render(i);
    f.right = render(i + kBaseline / kStep);
    cv::Mat mask(f.left.size(), CV_8U, cv::Scalar(0));
    mask(cv::Rect(30, 80, 50, 60)).setTo(1);  // a parked car on the near plane (the view moves 3 px per frame)
    const FrontendFrame out = fe.process(f, mask);
    if (i > 0) {
      ASSERT_TRUE(out.pnp_ok) << i;
      EXPECT_NEAR(out.T_c1_c0.translation().x(), -kStep, 0.01) << i;
    }
    for (const BaselineMotion& b : out.baselines) {
      EXPECT_TRUE(b.chained);
      const Eigen::Vector3d truth(-kStep * b.frames, 0.0, 0.0);
      EXPECT_LT((b.T_c1_c0.translation() - truth).norm(), 0.01 * b.frames) << i << " over " << b.frames;
      ++checked;
    }
    for (const FrameFeature& ft : out.features)
      if (ft.region && ft.decision.baseline.frames > 0) ++candidates, kept += ft.cls() == FeatureClass::kCandidateKept;
  }
  std::printf("chained long-baseline motions checked: %d; parked candidates kept %d / %d\n", checked, kept,
              candidates);
  EXPECT_GE(checked, 4);
  EXPECT_GE(candidates, 20);
  EXPECT_GE(kept, candidates * 9 / 10);
}
