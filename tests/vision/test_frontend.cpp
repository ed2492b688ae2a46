#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <filesystem>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"
#include "vision/frontend.h"
#include "frontend_test_scene.h"

using namespace canyon;
using namespace canyon::vision;
using namespace canyon::vision::test;

namespace {

// Still background with a textured 60x60 "object" moving 3 px per frame to the right.
StereoFrame sceneFrame(int i, cv::Rect* box) {
  static const cv::Mat bg = texture({320, 240}, 11), obj = texture({60, 60}, 12);
  StereoFrame f;
  f.index = static_cast<std::size_t>(i);
  f.stamp_ns = i * 100'000'000LL;
  f.left = bg.clone();
  *box = cv::Rect(60 + 3 * i, 90, 60, 60);
  obj.copyTo(f.left(*box));
  return f;
}

}  // namespace

TEST(Frontend, FlagsAMovingObjectInItsMask) {
  FrontendOptions o;
  o.tracker.max_features = 150;
  o.tracker.min_distance_px = 12;
  Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  int dynamic_in_box = 0, static_outside = 0, wrong = 0;
  for (int i = 0; i < 8; ++i) {
    cv::Rect box;
    const StereoFrame f = sceneFrame(i, &box);
    cv::Mat mask(f.left.size(), CV_8U, cv::Scalar(0));
    mask(box).setTo(1);
    const FrontendFrame out = fe.process(f, mask);
    EXPECT_EQ(out.mask_source, MaskSource::kGiven);
    if (i > 0) {
      EXPECT_EQ(out.model, MotionModel::kZeroFlow);
    }
    const cv::Rect inner(box.x + 8, box.y + 8, box.width - 16, box.height - 16);  // clear of the edges
    for (const FrameFeature& ft : out.features) {
      if (ft.track_length < 2) continue;
      if (inner.contains(ft.px_left)) {
        dynamic_in_box += ft.cls() == FeatureClass::kDynamic;
        wrong += ft.cls() != FeatureClass::kDynamic;
      } else if (!box.contains(ft.px_left)) {
        static_outside += ft.cls() == FeatureClass::kStatic;
        wrong += ft.cls() == FeatureClass::kDynamic;
      }
    }
  }
  EXPECT_GE(dynamic_in_box, 15);
  EXPECT_GT(static_outside, 300);
  EXPECT_LE(wrong, 3);
}

TEST(Frontend, MaskProviderRunsOnKeyframesAndMasksArePropagated) {
  FrontendOptions o;
  o.keyframe.max_interval_s = 0.3;  // still camera: keyframes by time
  Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  std::vector<std::size_t> asked;
  fe.setMaskProvider([&](const StereoFrame& f) -> std::optional<cv::Mat> {
    asked.push_back(f.index);
    cv::Mat m(f.left.size(), CV_8U, cv::Scalar(0));
    m(cv::Rect(60 + 3 * static_cast<int>(f.index), 90, 60, 60)).setTo(1);
    return m;
  });
  std::vector<MaskSource> sources;
  for (int i = 0; i < 8; ++i) {
    cv::Rect box;
    const FrontendFrame out = fe.process(sceneFrame(i, &box));
    sources.push_back(out.mask_source);
    if (out.mask_source == MaskSource::kPropagated) {
      // The propagated region has followed the object (within the dilation and fit error).
      const cv::Rect got = cv::boundingRect(out.mask);
      EXPECT_NEAR(got.x, box.x, 4) << "frame " << i;
    }
  }
  EXPECT_EQ(asked, (std::vector<std::size_t>{0, 3, 6}));
  EXPECT_EQ(sources[0], MaskSource::kProvider);
  EXPECT_EQ(sources[1], MaskSource::kPropagated);
  EXPECT_EQ(sources[3], MaskSource::kProvider);
}

TEST(Frontend, RejectsAMaskOfTheWrongSize) {
  Frontend fe(kCam, std::nullopt);
  cv::Rect box;
  EXPECT_THROW(fe.process(sceneFrame(0, &box), cv::Mat(10, 10, CV_8U, cv::Scalar(0))), std::invalid_argument);
}

TEST(Frontend, StereoFramesGetDepth) {
  // A fronto-parallel textured plane 5 m away seen by a 0.1 m stereo pair: disparity 6 px.
  const cv::Mat left = texture({320, 240}, 21);
  cv::Mat right(left.size(), CV_8U, cv::Scalar(0));
  left.colRange(6, 320).copyTo(right.colRange(0, 314));
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  T_c0_c1.translation().x() = 0.1;
  Frontend fe(kCam, kCam, T_c0_c1);
  StereoFrame f;
  f.left = left;
  f.right = right;
  const FrontendFrame out = fe.process(f);
  ASSERT_GT(out.stereo_matches, 50);
  for (const FrameFeature& ft : out.features) {
    if (!ft.has_right || ft.px_right.x < 10.f) continue;  // LK is biased where its window leaves the image
    EXPECT_NEAR(ft.depth_m, 5.0, 0.1) << ft.px_left << " " << ft.px_right;
    EXPECT_NEAR(ft.p_c.z(), ft.depth_m, 1e-12);
  }
}

TEST(Frontend, FromCalibrationYaml) {
  Calibration c;
  CameraCalibration cam;
  cam.width = 320;
  cam.height = 240;
  cam.fx = cam.fy = 300;
  cam.cx = 160;
  cam.cy = 120;
  cam.dist = {-0.1, 0.01, 0.0, 0.0};
  c.cameras = {cam, cam};
  c.cameras[1].name = "cam1";
  c.cameras[1].T_b_c.translation().x() = 0.1;
  const auto path = std::filesystem::temp_directory_path() / "canyon_frontend_calib.yaml";
  config::writeCalibration(path.string(), c);
  Frontend fe = Frontend::fromCalibrationFile(path.string());
  std::filesystem::remove(path);
  cv::Rect box;
  const FrontendFrame out = fe.process(sceneFrame(0, &box));
  EXPECT_GT(out.features.size(), 50u);
  EXPECT_EQ(fe.tracker().camera().distortionModel(), DistortionModel::kRadTan);
  EXPECT_THROW(Frontend::fromCalibrationFile("/nonexistent/calib.yaml"), InputError);
}

namespace {

// Still background; object A drifts 0.6 px per frame to the right (below the two-frame flow
// limit of 1.25 px), object B stands still. Both are masked. Sub-pixel shifts by warpAffine.
StereoFrame slowScene(int i, cv::Rect* box_a, cv::Rect* box_b) {
  static const cv::Mat bg = texture({320, 240}, 21), a = texture({60, 60}, 22), b = texture({60, 60}, 23);
  StereoFrame f;
  f.index = static_cast<std::size_t>(i);
  f.stamp_ns = i * 100'000'000LL;
  f.left = bg.clone();
  const double dx = 0.6 * i;
  cv::Mat canvas = f.left.clone();
  cv::Mat shifted;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, 0);
  cv::Mat big(240, 320, CV_8U, cv::Scalar(0)), sel(240, 320, CV_8U, cv::Scalar(0));
  a.copyTo(big(cv::Rect(40, 90, 60, 60)));
  sel(cv::Rect(40, 90, 60, 60)).setTo(255);
  cv::Mat big_w, sel_w;
  cv::warpAffine(big, big_w, M, big.size(), cv::INTER_LINEAR);
  cv::warpAffine(sel, sel_w, M, sel.size(), cv::INTER_LINEAR);
  big_w.copyTo(f.left, sel_w > 128);
  b.copyTo(f.left(cv::Rect(200, 90, 60, 60)));
  *box_a = cv::Rect(40 + static_cast<int>(std::floor(dx)), 90, 61, 60);
  *box_b = cv::Rect(200, 90, 60, 60);
  return f;
}

struct SlowCounts {
  int a_dynamic = 0, a_obs = 0, b_kept = 0, b_obs = 0, long_run = 0;
};

SlowCounts runSlowScene(int baseline_frames) {
  FrontendOptions o;
  o.tracker.max_features = 150;
  o.tracker.min_distance_px = 12;
  o.baseline_frames = baseline_frames;
  Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  SlowCounts c;
  for (int i = 0; i < 10; ++i) {
    cv::Rect box_a, box_b;
    const StereoFrame f = slowScene(i, &box_a, &box_b);
    cv::Mat mask(f.left.size(), CV_8U, cv::Scalar(0));
    mask(box_a).setTo(1);
    mask(box_b).setTo(2);
    const FrontendFrame out = fe.process(f, mask);
    if (i < 5) continue;  // from frame 5 on every track has the full baseline
    const cv::Rect inner_a(box_a.x + 8, box_a.y + 8, box_a.width - 16, box_a.height - 16);
    const cv::Rect inner_b(box_b.x + 8, box_b.y + 8, box_b.width - 16, box_b.height - 16);
    for (const FrameFeature& ft : out.features) {
      if (ft.track_length < 6) continue;
      c.long_run += ft.decision.baseline.frames > 0;
      if (inner_a.contains(ft.px_left)) ++c.a_obs, c.a_dynamic += ft.cls() == FeatureClass::kDynamic;
      if (inner_b.contains(ft.px_left)) ++c.b_obs, c.b_kept += ft.cls() == FeatureClass::kCandidateKept;
    }
  }
  return c;
}

}  // namespace

TEST(Frontend, LongBaselineCatchesASlowMover) {
  // Two frames: 0.6 px of motion passes the 1.25 px flow limit; five frames: 3 px fails it.
  const SlowCounts two = runSlowScene(0), five = runSlowScene(5);
  ASSERT_GE(two.a_obs, 15);
  ASSERT_GE(five.a_obs, 15);
  ASSERT_GE(five.b_obs, 15);
  std::printf("slow mover flagged: two-frame %d / %d, five-frame %d / %d; standing kept %d / %d\n", two.a_dynamic,
              two.a_obs, five.a_dynamic, five.a_obs, five.b_kept, five.b_obs);
  EXPECT_LT(two.a_dynamic, two.a_obs / 4);
  EXPECT_EQ(two.long_run, 0);
  EXPECT_GT(five.long_run, 0);
  EXPECT_GE(five.a_dynamic, five.a_obs * 9 / 10);
  EXPECT_EQ(five.b_kept, five.b_obs);  // the standing object keeps every feature
}

TEST(Frontend, TracksKeepTheirLabelBetweenMasks) {
  // Between keyframes the propagated region (dilated, fitted) also covers background just
  // ahead of the moving object. A background track that was outside the region on the mask's
  // frame keeps label 0 (labels_by_track); the object's own tracks keep theirs.
  auto run = [](bool by_track, int& bg_in_region, int& obj_labelled, int& obj_obs) {
    FrontendOptions o;
    o.keyframe.max_interval_s = 0.3;  // keyframes 0, 3, 6 by time
    o.tracker.max_features = 400;
    o.tracker.min_distance_px = 5;
    o.labels_by_track = by_track;
    Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
    fe.setMaskProvider([&](const StereoFrame& f) -> std::optional<cv::Mat> {
      cv::Mat m(f.left.size(), CV_8U, cv::Scalar(0));
      m(cv::Rect(60 + 3 * static_cast<int>(f.index), 90, 60, 60)).setTo(1);
      return m;
    });
    bg_in_region = obj_labelled = obj_obs = 0;
    for (int i = 0; i < 9; ++i) {
      cv::Rect box;
      const FrontendFrame out = fe.process(sceneFrame(i, &box));
      if (out.mask_source != MaskSource::kPropagated) continue;
      const cv::Rect inner(box.x + 3, box.y + 3, box.width - 6, box.height - 6);
      const cv::Rect outer(box.x - 12, box.y - 12, box.width + 24, box.height + 24);
      for (const FrameFeature& ft : out.features) {
        if (ft.track_length < 3) continue;  // seen on the last mask frame or before
        if (inner.contains(ft.px_left)) {
          ++obj_obs;
          obj_labelled += ft.region != 0;
        } else if (!box.contains(ft.px_left) && outer.contains(ft.px_left)) {
          bg_in_region += ft.region != 0;
        }
      }
    }
  };
  int bg_track = 0, obj_track = 0, n_track = 0, bg_warp = 0, obj_warp = 0, n_warp = 0;
  run(true, bg_track, obj_track, n_track);
  run(false, bg_warp, obj_warp, n_warp);
  std::printf("background tracks in a region: %d by track, %d by the propagated mask; object %d/%d, %d/%d\n",
              bg_track, bg_warp, obj_track, n_track, obj_warp, n_warp);
  EXPECT_GT(bg_warp, 0);  // the propagated mask does cover background next to the object
  EXPECT_LE(bg_track, bg_warp / 5);  // (measured 1 vs 18: a corner on the outline, dragged)
  EXPECT_GT(n_track, 10);
  EXPECT_EQ(obj_track, n_track);
}
