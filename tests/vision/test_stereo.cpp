#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/data_paths.h"
#include "vision/feature_tracker.h"
#include "vision/kitti_calib.h"
#include "vision/stereo_matcher.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct KittiPair {
  cv::Mat left, right;
  KittiStereoCalibration calib;
};

std::optional<KittiPair> loadKitti() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  const auto dir = *root / "camera/kitti_odometry00";
  KittiPair k;
  k.left = cv::imread((dir / "stereo_left.png").string(), cv::IMREAD_GRAYSCALE);
  k.right = cv::imread((dir / "stereo_right.png").string(), cv::IMREAD_GRAYSCALE);
  if (k.left.empty() || k.right.empty()) return std::nullopt;
  k.calib = readKittiCalibration((dir / "calib.txt").string(), k.left.cols, k.left.rows);
  return k;
}

}  // namespace

TEST(StereoMatcher, SyntheticShiftGivesDepth) {
  // A textured image and its copy shifted 12 px left: every match has disparity 12 and dy 0.
  cv::Mat left(240, 320, CV_8U);
  cv::randu(left, 0, 255);
  cv::GaussianBlur(left, left, cv::Size(7, 7), 2.0);
  cv::Mat right(left.size(), CV_8U, cv::Scalar(0));
  left.colRange(12, left.cols).copyTo(right.colRange(0, left.cols - 12));
  const CameraModel cam(320, 240, 300, 300, 160, 120, DistortionModel::kNone, {});
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  T_c0_c1.translation().x() = 0.1;
  const StereoMatcher sm(cam, cam, T_c0_c1);
  const std::vector<cv::Point2f> px = {{100, 100}, {200, 150}, {150, 60}};
  const auto m = sm.match(buildPyramid(left, 21, 3), right, px);
  for (const StereoMatch& s : m) {
    ASSERT_TRUE(s.valid);
    EXPECT_NEAR(s.disparity_px, 12.0, 0.05);
    EXPECT_NEAR(s.dy_px, 0.0, 0.05);
    EXPECT_NEAR(s.depth_m, 300 * 0.1 / 12.0, 0.01);
  }
}

TEST(StereoMatcher, RectifiesAVergedPair) {
  // Right camera 0.2 m to the right and yawed 2 degrees: rectified rows of a point agree.
  const CameraModel cam(640, 480, 500, 500, 320, 240, DistortionModel::kNone, {});
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  T_c0_c1.translation() = Eigen::Vector3d(0.2, 0.01, 0.0);
  T_c0_c1.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const StereoMatcher sm(cam, cam, T_c0_c1);
  const Eigen::Vector3d p_c0(1.0, -0.5, 6.0);
  const Eigen::Vector3d p_c1 = T_c0_c1.inverse() * p_c0;
  const Eigen::Vector2d rl = sm.rectifyLeft(p_c0.head<2>() / p_c0.z());
  const Eigen::Vector2d rr = sm.rectifyRight(p_c1.head<2>() / p_c1.z());
  EXPECT_NEAR(rl.y(), rr.y(), 1e-12);
  EXPECT_GT(rl.x(), rr.x());
  const double z_r = sm.baseline() / (rl.x() - rr.x());  // |t| over the normalised disparity
  const Eigen::Vector3d back = sm.R_r_c0().transpose() * (z_r * Eigen::Vector3d(rl.x(), rl.y(), 1.0));
  EXPECT_LT((back - p_c0).norm(), 1e-4);
}

TEST(StereoMatcher, KittiEpipolarErrorAndRoadDepth) {
  const auto k = loadKitti();
  if (!k) GTEST_SKIP() << "skipped: data not found";
  const CameraModel left = CameraModel::fromCalibration(k->calib.left);
  const CameraModel right = CameraModel::fromCalibration(k->calib.right);
  const StereoMatcher sm(left, right, k->calib.right.T_b_c);
  TrackerOptions to;
  to.max_features = 400;
  to.min_distance_px = 12;
  FeatureTracker tracker(left, to);
  tracker.track(k->left);
  std::vector<cv::Point2f> px;
  for (const Track& t : tracker.tracks()) px.push_back(t.px);
  const auto matches = sm.match(tracker.pyramid(), k->right, px);
  std::vector<double> dy, road_ratio;
  int valid = 0;
  const double fx = left.fx(), cy = left.cy(), h_cam = 1.65;  // KITTI camera height above the road, m
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const StereoMatch& m = matches[i];
    if (!m.valid) continue;
    ++valid;
    EXPECT_GT(m.disparity_px, 0.0);
    dy.push_back(std::abs(m.dy_px));
    // The road in front of the car: lower image rows, between the left kerb and the parked car.
    if (px[i].y > 240.f && px[i].x > 400.f && px[i].x < 740.f) {
      road_ratio.push_back(m.depth_m / (fx * h_cam / (px[i].y - cy)));
    }
  }
  ASSERT_GT(valid, 150) << "of " << px.size();
  ASSERT_GE(road_ratio.size(), 10u);
  const double med_dy = median(dy);
  const double med_ratio = median(road_ratio);
  const auto within = std::count_if(road_ratio.begin(), road_ratio.end(), [](double r) { return std::abs(r - 1.0) < 0.2; });
  std::printf("KITTI stereo: %d of %zu matched, median |dy| %.3f px, road points %zu, median Z/Z_plane %.3f, "
              "within 20%%: %ld\n", valid, px.size(), med_dy, road_ratio.size(), med_ratio, static_cast<long>(within));
  EXPECT_LT(med_dy, 1.0);
  EXPECT_NEAR(med_ratio, 1.0, 0.2);
  EXPECT_GE(static_cast<double>(within), 0.8 * static_cast<double>(road_ratio.size()));
}
