// The whole front-end on the KITTI data: the stereo pair (frame 0) followed by the left-only
// frames 1-5 of sequence 00. Frame 1 gets the metric motion by PnP on frame 0's stereo depths;
// later frames are mono (no right image) and use the essential matrix.
#include <gtest/gtest.h>

#include <map>

#include <opencv2/imgcodecs.hpp>

#include "common/data_paths.h"
#include "vision/detector.h"
#include "vision/frontend.h"
#include "vision/kitti_calib.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

struct Kitti {
  KittiStereoCalibration calib;
  std::vector<StereoFrame> frames;
};

std::optional<Kitti> loadKitti() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  const auto dir = *root / "camera/kitti_odometry00";
  Kitti k;
  StereoFrame f0;
  f0.left = cv::imread((dir / "stereo_left.png").string(), cv::IMREAD_GRAYSCALE);
  f0.right = cv::imread((dir / "stereo_right.png").string(), cv::IMREAD_GRAYSCALE);
  if (f0.left.empty() || f0.right.empty()) return std::nullopt;
  k.frames.push_back(f0);
  for (int i = 1; i <= 5; ++i) {
    StereoFrame f;
    f.index = static_cast<std::size_t>(i);
    f.stamp_ns = i * 103'600'000LL;  // KITTI's ~9.65 Hz
    f.left = cv::imread((dir / ("seq_00000" + std::to_string(i) + ".png")).string(), cv::IMREAD_GRAYSCALE);
    if (f.left.empty()) return std::nullopt;
    k.frames.push_back(f);
  }
  k.calib = readKittiCalibration((dir / "calib.txt").string(), f0.left.cols, f0.left.rows);
  return k;
}

}  // namespace

TEST(FrontendKitti, StereoThenMonoSequence) {
  const auto k = loadKitti();
  if (!k) GTEST_SKIP() << "skipped: data not found";
  Calibration calib;
  calib.cameras = {k->calib.left, k->calib.right};
  FrontendOptions o;
  o.tracker.max_features = 250;
  o.stereo.klt_levels = 3;
  Frontend fe = Frontend::fromCalibration(calib, o);
  std::map<uint64_t, int> seen;
  for (std::size_t i = 0; i < k->frames.size(); ++i) {
    const FrontendFrame out = fe.process(k->frames[i]);
    const int n = static_cast<int>(out.features.size());
    const int tracked = n - out.tracker.detected;
    std::printf("frame %zu: %d features (%d tracked), %d stereo, model %s, pnp %d |t| %.2f m, static %d outlier %d, "
                "%.1f ms\n", i, n, tracked, out.stereo_matches, toString(out.model), out.pnp_ok,
                out.T_c1_c0.translation().norm(), out.count(FeatureClass::kStatic), out.count(FeatureClass::kOutlier),
                out.timing.total_ms);
    if (i == 0) {
      EXPECT_GT(out.stereo_matches, n / 2);
      continue;
    }
    EXPECT_EQ(out.model, MotionModel::kEpipolar) << "frame " << i;
    EXPECT_GT(out.count(FeatureClass::kStatic), 4 * out.count(FeatureClass::kOutlier)) << "frame " << i;
    EXPECT_GT(tracked, n / 2) << "frame " << i;
    if (i == 1) {
      // Metric motion from frame 0's depths: the car drives forward about 1 m per frame.
      ASSERT_TRUE(out.pnp_ok);
      const Eigen::Vector3d t = out.T_c1_c0.translation();
      EXPECT_LT(t.z(), -0.3);
      EXPECT_GT(t.norm(), 0.3);
      EXPECT_LT(t.norm(), 2.5);
      EXPECT_LT(t.z() / t.norm(), -0.9);
    }
    for (const FrameFeature& f : out.features) seen[f.id] = f.track_length;
  }
  int long_tracks = 0;
  for (const auto& [id, len] : seen) long_tracks += len >= 5;
  EXPECT_GT(long_tracks, 50);
}

TEST(FrontendKitti, ParkedCarsKeepTheirFeatures) {
  // With the detector's mask: the parked cars are candidates that pass both tests.
  const auto k = loadKitti();
  const auto models = modelsRoot(CANYON_SOURCE_DIR);
  if (!k || !models) GTEST_SKIP() << "skipped: data not found";
  const auto cfg = *models / "yolo-fastest-1.1_coco/yolo-fastest-1.1-xl.cfg";
  if (!std::filesystem::exists(cfg)) GTEST_SKIP() << "skipped: data not found";
  DetectorOptions dopt;
  dopt.model_path = cfg.string();
  std::unique_ptr<Detector> det = makeDetector(dopt);
  Calibration calib;
  calib.cameras = {k->calib.left, k->calib.right};
  FrontendOptions o;
  o.tracker.max_features = 250;
  o.keyframe.max_interval_s = 0.0;  // a detector run on every frame
  Frontend fe = Frontend::fromCalibration(calib, o);
  fe.setMaskProvider([&](const StereoFrame& f) -> std::optional<cv::Mat> { return det->detect(f.left).mask; });
  int kept = 0, dynamic = 0, candidates = 0;
  for (std::size_t i = 0; i < k->frames.size(); ++i) {
    const FrontendFrame out = fe.process(k->frames[i]);
    kept += out.count(FeatureClass::kCandidateKept);
    dynamic += out.count(FeatureClass::kDynamic);
    for (const FrameFeature& f : out.features) candidates += f.region != 0 && f.track_length > 1;
    if (i == 1) {
      for (const FrameFeature& f : out.features)
        if (f.region) std::printf("  region %d at (%.0f, %.0f): %s\n", f.region, f.px_left.x, f.px_left.y, f.decision.reason().c_str());
    }
  }
  std::printf("KITTI with detector: %d candidate observations, %d kept, %d dynamic\n", candidates, kept, dynamic);
  EXPECT_GT(candidates, 20);
  EXPECT_GT(kept, 3 * dynamic);
}
