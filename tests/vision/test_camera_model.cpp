#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>

#include "vision/camera_model.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

CameraModel radtan() {
  return CameraModel(752, 480, 458.654, 457.296, 367.215, 248.375, DistortionModel::kRadTan,
                     {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05});  // EuRoC cam0
}
CameraModel radtan5() {
  return CameraModel(752, 480, 460.0, 459.0, 370.0, 245.0, DistortionModel::kRadTan, {-0.3, 0.1, 2e-4, -1e-4, -0.02});
}
CameraModel equidistant() {
  return CameraModel(752, 480, 380.0, 381.0, 376.0, 240.0, DistortionModel::kEquidistant, {0.02, -0.01, 0.004, -0.001});
}

std::vector<Eigen::Vector3d> randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(1.0, 30.0);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double zz = z(rng);
    p.emplace_back(xy(rng) * zz, xy(rng) * zz * 0.7, zz);
  }
  return p;
}

}  // namespace

TEST(CameraModel, ProjectUnprojectIdentity) {
  for (const CameraModel& cam : {radtan(), radtan5(), equidistant()}) {
    for (const Eigen::Vector3d& p : randomPoints(500, 1)) {
      const auto uv = cam.project(p);
      ASSERT_TRUE(uv);
      const Eigen::Vector3d b = cam.unproject(*uv);
      EXPECT_LT((b - p.normalized()).norm(), 1e-9);
      EXPECT_LT((cam.normalizedToPixel(cam.pixelToNormalized(*uv)) - *uv).norm(), 1e-8);
    }
  }
}

TEST(CameraModel, BehindCameraDoesNotProject) {
  EXPECT_FALSE(radtan().project({0.1, 0.2, -1.0}));
  EXPECT_FALSE(radtan().project({0.1, 0.2, 0.0}));
}

TEST(CameraModel, AgreesWithOpenCvProjectPoints) {
  const auto pts = randomPoints(300, 2);
  std::vector<cv::Point3d> obj;
  for (const auto& p : pts) obj.emplace_back(p.x(), p.y(), p.z());
  const cv::Vec3d rvec(0, 0, 0), tvec(0, 0, 0);
  for (const CameraModel& cam : {radtan(), radtan5()}) {
    std::vector<cv::Point2d> ref;
    cv::projectPoints(obj, rvec, tvec, cv::Mat(cam.cameraMatrix()), cam.coeffs(), ref);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d uv = *cam.project(pts[i]);
      EXPECT_NEAR(uv.x(), ref[i].x, 1e-6);
      EXPECT_NEAR(uv.y(), ref[i].y, 1e-6);
    }
  }
  const CameraModel fe = equidistant();
  std::vector<cv::Point2d> ref;
  cv::fisheye::projectPoints(obj, ref, rvec, tvec, cv::Mat(fe.cameraMatrix()), fe.coeffs());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d uv = *fe.project(pts[i]);
    EXPECT_NEAR(uv.x(), ref[i].x, 1e-6);
    EXPECT_NEAR(uv.y(), ref[i].y, 1e-6);
  }
}

TEST(CameraModel, UndistortAgreesWithOpenCv) {
  const CameraModel cam = radtan();
  std::vector<cv::Point2f> px;
  for (int v = 20; v < 480; v += 60)
    for (int u = 20; u < 752; u += 80) px.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> ref;
  cv::undistortPoints(px, ref, cv::Mat(cam.cameraMatrix()), cam.coeffs(), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  const auto ours = cam.undistortPoints(px);
  for (std::size_t i = 0; i < px.size(); ++i) {
    // OpenCV iterates in float; agreement to its precision (about 1e-6 in normalised units).
    EXPECT_NEAR(ours[i].x(), ref[i].x, 2e-5);
    EXPECT_NEAR(ours[i].y(), ref[i].y, 2e-5);
  }
}

TEST(CameraModel, JacobianMatchesCentralDifferences) {
  for (const CameraModel& cam : {radtan(), radtan5(), equidistant()}) {
    for (const Eigen::Vector3d& p : randomPoints(50, 3)) {
      Eigen::Matrix<double, 2, 3> J;
      ASSERT_TRUE(cam.project(p, &J));
      Eigen::Matrix<double, 2, 3> Jn;
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
        Eigen::Vector3d a = p, b = p;
        a[k] += h;
        b[k] -= h;
        Jn.col(k) = (*cam.project(a) - *cam.project(b)) / (2 * h);
      }
      EXPECT_LT((J - Jn).norm() / Jn.norm(), 1e-6);
    }
  }
}

TEST(CameraModel, RejectsBadParameters) {
  EXPECT_THROW(CameraModel(10, 10, 0.0, 1, 0, 0, DistortionModel::kNone, {}), std::invalid_argument);
  EXPECT_THROW(CameraModel(10, 10, 1, 1, 0, 0, DistortionModel::kRadTan, {0.1}), std::invalid_argument);
  EXPECT_THROW(CameraModel(10, 10, 1, 1, 0, 0, DistortionModel::kEquidistant, {0.1, 0, 0, 0, 0}),
               std::invalid_argument);
  CameraCalibration c;
  c.fx = c.fy = 400;
  c.distortion = "fov";
  EXPECT_THROW(CameraModel::fromCalibration(c), std::invalid_argument);
  c.distortion = "radtan";
  c.dist = {-0.2, 0.05, 0, 0};
  EXPECT_EQ(CameraModel::fromCalibration(c).distortionModel(), DistortionModel::kRadTan);
}
