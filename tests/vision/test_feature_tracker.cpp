#include <gtest/gtest.h>

#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/data_paths.h"
#include "vision/feature_tracker.h"
#include "frontend_test_scene.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

const CameraModel kKitti(1241, 376, 718.856, 718.856, 607.1928, 185.2157, DistortionModel::kNone, {});

std::optional<std::vector<cv::Mat>> kittiSequence() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  std::vector<cv::Mat> seq;
  for (int i = 1; i <= 5; ++i) {
    const auto p = *root / "camera/kitti_odometry00" / ("seq_00000" + std::to_string(i) + ".png");
    seq.push_back(cv::imread(p.string(), cv::IMREAD_GRAYSCALE));
    if (seq.back().empty()) return std::nullopt;
  }
  return seq;
}

cv::Mat texture(cv::Size s, unsigned seed) { return test::texture(s, seed, 9, 2.5); }

}  // namespace

TEST(FeatureTracker, FollowsAKnownShiftAndKeepsIds) {
  const cv::Mat a = texture({400, 300}, 7);
  cv::Mat b;
  const cv::Matx23d shift(1, 0, 3.5, 0, 1, -2.25);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const CameraModel cam(400, 300, 300, 300, 200, 150, DistortionModel::kNone, {});
  FeatureTracker tr(cam);
  tr.track(a);
  std::map<uint64_t, cv::Point2f> first;
  for (const Track& t : tr.tracks()) first[t.id] = t.px;
  ASSERT_GT(first.size(), 100u);
  tr.track(b);
  int followed = 0;
  for (const Track& t : tr.tracks()) {
    if (!first.count(t.id)) continue;
    ++followed;
    EXPECT_EQ(t.length, 2);
    EXPECT_NEAR(t.px.x - first[t.id].x, 3.5, 0.1);
    EXPECT_NEAR(t.px.y - first[t.id].y, -2.25, 0.1);
    EXPECT_EQ(t.prev_px, first[t.id]);
  }
  EXPECT_GT(followed, static_cast<int>(0.9 * static_cast<double>(first.size())));
  EXPECT_LE(static_cast<int>(tr.tracks().size()), tr.options().max_features);
}

TEST(FeatureTracker, GridSpreadsFeatures) {
  const cv::Mat a = texture({640, 480}, 3);
  const CameraModel cam(640, 480, 400, 400, 320, 240, DistortionModel::kNone, {});
  FeatureTracker tr(cam);
  tr.track(a);
  std::vector<int> per_cell(40, 0);
  for (const Track& t : tr.tracks()) per_cell[static_cast<std::size_t>(static_cast<int>(t.px.y / 96) * 8 + static_cast<int>(t.px.x / 80))]++;
  for (int n : per_cell) EXPECT_GE(n, 2);
  for (const Track& a1 : tr.tracks()) {
    for (const Track& b1 : tr.tracks()) {
      if (a1.id != b1.id) {
        EXPECT_GE(cv::norm(a1.px - b1.px), 19.0);
      }
    }
  }
}

TEST(FeatureTracker, RotationPredictionRescuesFastTurns) {
  // A 7 degree yaw between frames (about 50 px of flow): the gyro-predicted start converges
  // where the plain start fails more often.
  const auto seq = kittiSequence();
  if (!seq) GTEST_SKIP() << "skipped: data not found";
  const cv::Mat& a = (*seq)[0];
  const Eigen::Matrix3d R_c1_c0 = Eigen::AngleAxisd(7.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d K;
  K << kKitti.fx(), 0, kKitti.cx(), 0, kKitti.fy(), kKitti.cy(), 0, 0, 1;
  const Eigen::Matrix3d H = K * R_c1_c0 * K.inverse();
  cv::Matx33d Hcv;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv(r, c) = H(r, c);
  cv::Mat b;
  cv::warpPerspective(a, b, Hcv, a.size());
  auto run = [&](bool predict) {
    TrackerOptions o;
    o.klt_levels = 2;
    FeatureTracker tr(kKitti, o);
    tr.track(a);
    const int before = static_cast<int>(tr.tracks().size());
    tr.trackExisting(b, predict ? std::optional<Eigen::Matrix3d>(R_c1_c0) : std::nullopt);
    int correct = 0;
    for (const Track& t : tr.tracks()) {
      const Eigen::Vector3d q = H * Eigen::Vector3d(t.prev_px.x, t.prev_px.y, 1.0);
      if ((q.head<2>() / q.z() - Eigen::Vector2d(t.px.x, t.px.y)).norm() < 1.0) ++correct;
    }
    return std::pair<int, int>(correct, before);
  };
  const auto [with, n1] = run(true);
  const auto [without, n2] = run(false);
  std::printf("7 deg turn: %d of %d tracked correctly with the gyro prediction, %d without\n", with, n1, without);
  EXPECT_GT(with, without);
  EXPECT_GT(with, n1 / 2);  // the rest leave the image or lose texture at the border
}

TEST(FeatureTracker, KittiSequenceTracksPersistAndRansacInliersDominate) {
  const auto seq = kittiSequence();
  if (!seq) GTEST_SKIP() << "skipped: data not found";
  FeatureTracker tr(kKitti);
  tr.track((*seq)[0]);
  std::map<uint64_t, bool> from_first;
  for (const Track& t : tr.tracks()) from_first[t.id] = true;
  const auto n0 = static_cast<double>(from_first.size());
  for (std::size_t i = 1; i < seq->size(); ++i) {
    tr.track((*seq)[i]);
    const TrackerStats& s = tr.stats();
    std::printf("frame %zu: %d in, %d lost, %d fb-rejected, RANSAC %d inliers / %d outliers, %d new\n", i + 1,
                s.previous, s.klt_lost, s.fb_rejected, s.ransac_inliers, s.ransac_outliers, s.detected);
    EXPECT_TRUE(s.ransac_ran);
    EXPECT_GT(s.ransac_inliers, 4 * s.ransac_outliers) << "frame " << i + 1;
    EXPECT_GT(s.ransac_inliers, s.previous / 2);
  }
  int survivors = 0, max_len = 0;
  for (const Track& t : tr.tracks()) {
    max_len = std::max(max_len, t.length);
    if (from_first.count(t.id)) {
      ++survivors;
      EXPECT_EQ(t.length, 5);
    }
  }
  std::printf("tracks from frame 1 alive at frame 5: %d of %.0f\n", survivors, n0);
  EXPECT_EQ(max_len, 5);
  EXPECT_GT(survivors, 0.4 * n0);
}

TEST(FeatureTracker, DropAndReplenish) {
  const cv::Mat a = texture({320, 240}, 5);
  const CameraModel cam(320, 240, 250, 250, 160, 120, DistortionModel::kNone, {});
  TrackerOptions o;
  o.max_features = 60;
  FeatureTracker tr(cam, o);
  tr.track(a);
  ASSERT_EQ(static_cast<int>(tr.tracks().size()), 60);
  const uint64_t gone = tr.tracks()[0].id;
  tr.drop({gone});
  EXPECT_EQ(tr.tracks().size(), 59u);
  tr.track(a);
  EXPECT_EQ(static_cast<int>(tr.tracks().size()), 60);
  for (const Track& t : tr.tracks()) EXPECT_NE(t.id, gone);
  // A detection mask that forbids the left half.
  FeatureTracker tr2(cam, o);
  cv::Mat m(a.size(), CV_8U, cv::Scalar(0));
  m.colRange(160, 320).setTo(255);
  tr2.track(a, std::nullopt, m);
  for (const Track& t : tr2.tracks()) EXPECT_GE(t.px.x, 160.f);
}
