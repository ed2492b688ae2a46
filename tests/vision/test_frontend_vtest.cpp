// The dynamic filter on a real sequence: OpenCV's vtest.avi (static elevated camera, people
// walking). Ground truth comes from the tracks themselves: a track is TRULY MOVING when its
// mean flow over at least kMinFlowFrames measured frames exceeds kMovingPxPerFrame; tracks
// shorter than that are not scored. The mask comes from the Yolo-Fastest detector (darknet,
// models/yolo-fastest-1.1_coco) on keyframes, propagated in between.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include <map>

#include "common/data_paths.h"
#include "vision/detector.h"
#include "vision/frontend.h"
#include "vision/image_source.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

constexpr double kMovingPxPerFrame = 0.5;  // mean flow of a truly moving track, px/frame
constexpr int kMinFlowFrames = 5;          // measured frames for a track to be scored
constexpr int kFrames = 150;

struct Obs {
  uint64_t id;
  FeatureClass cls;
};

}  // namespace

TEST(FrontendVtest, FlagsWalkingPeople) {
  const auto data = dataRoot(CANYON_SOURCE_DIR);
  const auto models = modelsRoot(CANYON_SOURCE_DIR);
  if (!data || !models) GTEST_SKIP() << "skipped: data not found";
  const auto video = *data / "camera/opencv_samples/vtest.avi";
  const auto cfg = *models / "yolo-fastest-1.1_coco/yolo-fastest-1.1-xl.cfg";
  if (!std::filesystem::exists(video) || !std::filesystem::exists(cfg)) GTEST_SKIP() << "skipped: data not found";

  Diagnostics diag;
  VideoSource src(video, diag);
  DetectorOptions dopt;
  dopt.model_path = cfg.string();
  dopt.conf_threshold = 0.2f;
  std::unique_ptr<Detector> det = makeDetector(dopt);

  FrontendOptions o;
  o.drop_outliers = false;  // keep every track whole: the ground truth is computed from them
  o.tracker.max_features = 300;
  o.tracker.min_distance_px = 10;
  o.dynamic_hold_frames = 10;  // a foot planted mid-stride stays dynamic
  o.mask_margin_px = 10;       // the detector's boxes cut off arms and feet
  o.keyframe.max_interval_s = 0.5;  // static camera: keyframes (detector runs) by time, every 5 frames
  // CANYON_VTEST_OBJECT_TEST=1: the object-level test on (docs/vision.md measures both).
  if (const char* e = std::getenv("CANYON_VTEST_OBJECT_TEST"); e && std::string(e) == "1") o.filter.object_test = true;
  // The intrinsics are unknown; with a still camera only pixel residuals matter.
  const CameraModel cam(768, 576, 700, 700, 384, 288, DistortionModel::kNone, {});
  Frontend fe(cam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  int detections = 0;
  fe.setMaskProvider([&](const StereoFrame& f) -> std::optional<cv::Mat> {
    ++detections;
    return det->detect(f.left).mask;
  });

  std::vector<Obs> obs;
  std::map<uint64_t, std::pair<double, int>> flow;  // id -> (sum |flow|, measured frames)
  std::map<MotionModel, int> models_used;
  for (int i = 0; i < kFrames; ++i) {
    const auto f = src.next();
    ASSERT_TRUE(f);
    const FrontendFrame out = fe.process(*f);
    ++models_used[out.model];
    for (const FrameFeature& ft : out.features) {
      if (ft.track_length < 2) continue;
      auto& [sum, n] = flow[ft.id];
      sum += cv::norm(ft.flow_px);
      ++n;
      obs.push_back({ft.id, ft.cls()});
    }
  }
  int tp = 0, fp = 0, fn = 0, removed_tp = 0, moving_obs = 0, moving_tracks = 0, scored_tracks = 0;
  std::map<FeatureClass, int> cls_moving, cls_static;
  for (const auto& [id, sn] : flow) {
    if (sn.second >= kMinFlowFrames) {
      ++scored_tracks;
      moving_tracks += sn.first / sn.second > kMovingPxPerFrame;
    }
  }
  for (const Obs& ob : obs) {
    const auto& [sum, n] = flow[ob.id];
    if (n < kMinFlowFrames) continue;
    const bool moving = sum / n > kMovingPxPerFrame;
    const bool flagged = ob.cls == FeatureClass::kDynamic;
    (moving ? cls_moving : cls_static)[ob.cls]++;
    if (moving) ++moving_obs;
    if (flagged && moving) ++tp;
    if (flagged && !moving) ++fp;
    if (!flagged && moving) ++fn;
    if (moving && (flagged || ob.cls == FeatureClass::kOutlier)) ++removed_tp;
  }
  const double precision = tp + fp ? static_cast<double>(tp) / (tp + fp) : 0.0;
  const double recall = tp + fn ? static_cast<double>(tp) / (tp + fn) : 0.0;
  std::printf("vtest %d frames, %d detector calls: %d scored tracks, %d truly moving; %d moving observations\n",
              kFrames, detections, scored_tracks, moving_tracks, moving_obs);
  std::printf("flagged dynamic: precision %.3f recall %.3f (tp %d fp %d fn %d); removed (dynamic+outlier) recall %.3f\n",
              precision, recall, tp, fp, fn, moving_obs ? static_cast<double>(removed_tp) / moving_obs : 0.0);
  for (const auto& [c, n] : cls_moving) std::printf("  moving  %-15s %d\n", toString(c), n);
  for (const auto& [c, n] : cls_static) std::printf("  static  %-15s %d\n", toString(c), n);
  for (const auto& [m, n] : models_used) std::printf("  model %-11s %d frames\n", toString(m), n);
  EXPECT_EQ(models_used[MotionModel::kZeroFlow], kFrames - 1);  // the degenerate case, every frame
  EXPECT_GE(precision, 0.9);
  EXPECT_GE(recall, 0.8);
}
