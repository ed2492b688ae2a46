// The front-end's dynamic hold and the long baseline's rebase after a failed step
// (FrontendOptions::dynamic_hold_min_run, baseline_rebase).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/frontend.h"
#include "frontend_test_scene.h"

using namespace canyon;
using namespace canyon::vision;
using namespace canyon::vision::test;

namespace {

// Still camera and background. Object A (masked) jumps 4 px once, into frame 3, and then
// stands: one slipped step, as a track sliding at an outline shows it. Object B (masked)
// moves 3 px per frame up to frame 4 and then stands: a car pausing.
cv::Rect boxA(int i) { return {40 + (i >= 3 ? 4 : 0), 90, 60, 60}; }
cv::Rect boxB(int i) { return {180 + 3 * std::min(i, 4), 90, 60, 60}; }

StereoFrame frame(int i) {
  static const cv::Mat bg = texture({320, 240}, 31), a = texture({60, 60}, 32), b = texture({60, 60}, 33);
  StereoFrame f;
  f.index = static_cast<std::size_t>(i);
  f.stamp_ns = i * 100'000'000LL;
  f.left = bg.clone();
  a.copyTo(f.left(boxA(i)));
  b.copyTo(f.left(boxB(i)));
  return f;
}

struct Counts {
  int a_dynamic = 0, a_obs = 0, b_dynamic = 0, b_obs = 0;
};

Counts run(bool rebase, int min_run) {
  FrontendOptions o;
  o.tracker.max_features = 200;
  o.tracker.min_distance_px = 10;
  o.baseline_rebase = rebase;
  o.dynamic_hold_min_run = min_run;
  Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  Counts c;
  for (int i = 0; i < 9; ++i) {
    const StereoFrame f = frame(i);
    cv::Mat mask(f.left.size(), CV_8U, cv::Scalar(0));
    mask(boxA(i)).setTo(1);
    mask(boxB(i)).setTo(2);
    const FrontendFrame out = fe.process(f, mask);
    for (const FrameFeature& ft : out.features) {
      if (ft.track_length < 2) continue;
      const cv::Rect a = boxA(i), b = boxB(i);
      const bool dyn = ft.cls() == FeatureClass::kDynamic;
      if (i >= 4 && cv::Rect(a.x + 8, a.y + 8, a.width - 16, a.height - 16).contains(ft.px_left))
        ++c.a_obs, c.a_dynamic += dyn;  // after the slip
      if (i >= 5 && cv::Rect(b.x + 8, b.y + 8, b.width - 16, b.height - 16).contains(ft.px_left))
        ++c.b_obs, c.b_dynamic += dyn;  // the pause
    }
  }
  return c;
}

}  // namespace

TEST(FrontendHold, OneSlippedStepIsNotHeldAPauseIs) {
  const Counts now = run(true, 2), before = run(false, 1);
  std::printf("after one slipped step: dynamic %d / %d (before: %d / %d); pausing mover dynamic %d / %d (before "
              "%d / %d)\n",
              now.a_dynamic, now.a_obs, before.a_dynamic, before.a_obs, now.b_dynamic, now.b_obs, before.b_dynamic,
              before.b_obs);
  ASSERT_GE(now.a_obs, 15);
  ASSERT_GE(now.b_obs, 15);
  // Defaults: the slipped object's later observations are kept (no hold, and no long baseline
  // spanning the slip); the paused mover, flagged on four frames, is held.
  EXPECT_LE(now.a_dynamic, now.a_obs / 10);
  EXPECT_GE(now.b_dynamic, now.b_obs * 9 / 10);
  // Without the rebase and with any flag starting the hold, the slip flags the object's
  // tracks on every later frame of the test (measured 20 / 25; the others were born after it).
  EXPECT_GE(before.a_dynamic, before.a_obs * 3 / 4);
  EXPECT_GE(before.b_dynamic, before.b_obs * 9 / 10);
}
