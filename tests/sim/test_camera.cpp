#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"
#include "sim/camera_render.h"
#include "sim/dataset_writer.h"
#include "sim/world.h"
#include "solution/readers.h"
#include "temp_dir.h"

using namespace canyon;
using namespace canyon::sim;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

// Radial-tangential projection written out again from calib.yaml's numbers.
Eigen::Vector2d projectWithCalib(const CameraCalibration& c, const Eigen::Isometry3d& T_w_b, const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p = (T_w_b * c.T_b_c).inverse() * p_w;
  const double x = p.x() / p.z(), y = p.y() / p.z(), r2 = x * x + y * y;
  const double k1 = c.dist[0], k2 = c.dist[1], p1 = c.dist[2], p2 = c.dist[3];
  const double rad = 1 + k1 * r2 + k2 * r2 * r2;
  const double xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

Eigen::Vector2d undistortPx(const vision::CameraModel& m, const Eigen::Vector2d& uv) { return m.pixelToNormalized(uv); }

Eigen::Vector2d locateCorner(const cv::Mat& img, const Eigen::Vector2d& guess) {
  std::vector<cv::Point2f> pts = {cv::Point2f(static_cast<float>(std::round(guess.x())), static_cast<float>(std::round(guess.y())))};
  cv::cornerSubPix(img, pts, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return {pts[0].x, pts[0].y};
}

// An empty city: ground and sky only; the vehicle stands at its start for 10 s.
Scenario emptyScenario() {
  Scenario s;
  s.duration_s = 1.0;
  s.city.procedural = false;
  s.traffic.vehicles_per_km = s.traffic.pedestrians_per_km = s.traffic.parked_per_km = 0.0;
  s.camera.noise_dn = 0.0;
  return s;
}

Eigen::Isometry3d bodyPose(const World& w, double t) {
  const BodyState b = w.trajectory.at(t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = b.R_w_b;
  T.translation() = b.p_w_b;
  return T;
}

}  // namespace

TEST(Camera, LandmarksLandWhereCalibrationProjectsThem) {
  const World world = buildWorld(emptyScenario(), 1);
  const TempDir dir("camera_geometry");
  writeCalibrationFile(world, dir.string());
  writeTruth(world, dir.string());
  const Calibration calib = config::readCalibration((dir / "calib.yaml").string());
  ASSERT_EQ(calib.cameras.size(), 2u);
  // The truth pose as the dataset states it.
  Diagnostics diag;
  const auto truth = readTrajectory((dir / "truth.csv").string(), diag);
  ASSERT_FALSE(truth.empty());
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
  T_w_b.linear() = truth[0].q_enu_body.toRotationMatrix();
  T_w_b.translation() = world.frame.fromEcef(truth[0].pos);

  // 2 x 2 checker markers facing cam0, across the image: (x / z, y / z, z, size); the lowest row
  // stands closer, above the ground.
  cv::Mat checker(64, 64, CV_8UC1, cv::Scalar(230));
  checker(cv::Rect(0, 0, 32, 32)).setTo(20);
  checker(cv::Rect(32, 32, 32, 32)).setTo(20);
  const Texture tex(checker);
  StereoRenderer renderer(world);
  const Eigen::Isometry3d T_w_c0 = T_w_b * calib.cameras[0].T_b_c;
  std::vector<Eigen::Vector4d> layout = {{0.35, 0.0, 14.0, 0.8}, {-0.35, -0.2, 14.0, 0.8}};
  for (double x : {-0.75, 0.0, 0.75}) {
    layout.emplace_back(x, -0.45, 7.0, 0.8);
    layout.emplace_back(x, 0.0, 7.0, 0.8);
    layout.emplace_back(x, 0.30, 4.0, 0.4);
  }
  std::vector<Eigen::Vector3d> marks;
  for (const Eigen::Vector4d& m : layout) {
    const double z = m[2], half = 0.5 * m[3];
    const Eigen::Vector3d c_w = T_w_c0 * Eigen::Vector3d(m[0] * z, m[1] * z, z);
    const Eigen::Vector3d ex = T_w_c0.linear().col(0), ey = T_w_c0.linear().col(1);
    SceneQuad q;
    q.o = c_w - half * ex - half * ey, q.eu = ex, q.ev = ey, q.n = -T_w_c0.linear().col(2);
    q.lu = q.lv = m[3], q.tex = &tex, q.su = q.sv = 64 / m[3];
    renderer.addStaticQuad(q);
    marks.push_back(c_w);
  }
  StereoRenderer::Workspace ws;
  std::array<CameraImage, 2> img;
  renderer.render(0.0, 0, img, ws, true);
  const double baseline = (calib.cameras[1].T_b_c.translation() - calib.cameras[0].T_b_c.translation()).norm();
  EXPECT_NEAR(baseline, world.scenario.camera.baseline_m, 1e-12);
  double worst = 0.0, worst_disp = 0.0;
  for (const Eigen::Vector3d& m : marks) {
    const Eigen::Vector2d p0 = projectWithCalib(calib.cameras[0], T_w_b, m);
    const Eigen::Vector2d p1 = projectWithCalib(calib.cameras[1], T_w_b, m);
    ASSERT_TRUE(p0.x() > 5 && p0.y() > 5 && p0.x() < 746 && p0.y() < 474) << p0.transpose();
    const Eigen::Vector2d f0 = locateCorner(img[0].image, p0), f1 = locateCorner(img[1].image, p1);
    worst = std::max({worst, (f0 - p0).norm(), (f1 - p1).norm()});
    EXPECT_LT((f0 - p0).norm(), 0.5) << "cam0 at " << p0.transpose() << " found " << f0.transpose();
    EXPECT_LT((f1 - p1).norm(), 0.5) << "cam1 at " << p1.transpose() << " found " << f1.transpose();
    // Disparity of the rectified (undistorted) corners against the rendered depth.
    const float depth = img[0].depth.at<float>(static_cast<int>(std::round(f0.y())), static_cast<int>(std::round(f0.x())));
    const double z = (T_w_c0.inverse() * m).z();
    EXPECT_NEAR(depth, z, 0.01 * z) << p0.transpose();
    const double disparity = calib.cameras[0].fx * (undistortPx(renderer.model(), f0).x() - undistortPx(renderer.model(), f1).x());
    worst_disp = std::max(worst_disp, std::abs(disparity - calib.cameras[0].fx * baseline / depth));
    EXPECT_NEAR(disparity, calib.cameras[0].fx * baseline / depth, 0.5) << p0.transpose();
  }
  RecordProperty("worst_reprojection_px", std::to_string(worst));
  RecordProperty("worst_disparity_px", std::to_string(worst_disp));

  // Ground pixels: the rendered depth is the ray's hit on the plane z = 0.
  for (const cv::Point px : {cv::Point(376, 440), cv::Point(100, 460), cv::Point(650, 400)}) {
    const Eigen::Vector2d xn = undistortPx(renderer.model(), {px.x, px.y});
    const Eigen::Vector3d ray_w = T_w_c0.linear() * Eigen::Vector3d(xn.x(), xn.y(), 1.0);
    const double s = -T_w_c0.translation().z() / ray_w.z();  // ray parameter = depth along the axis
    EXPECT_NEAR(img[0].depth.at<float>(px), s, 0.01 * s) << px;
  }
}

TEST(Camera, MovingObjectsAppearInTheLabels) {
  Scenario s;
  s.duration_s = 20.0;
  s.traffic.vehicles_per_km = 30.0;
  s.traffic.pedestrians_per_km = 60.0;
  const World world = buildWorld(s, 2);
  StereoRenderer renderer(world);
  StereoRenderer::Workspace ws;
  std::array<CameraImage, 2> img;
  int checked = 0, moving_seen = 0;
  for (double t : {0.0, 4.0, 11.0, 14.0, 17.0}) {
    renderer.render(t, static_cast<int64_t>(t * 10), img, ws, true);
    const Eigen::Isometry3d T_w_b = bodyPose(world, t);
    for (int c = 0; c < 2; ++c) {
      const Eigen::Isometry3d T_w_c = T_w_b * world.calibration.cameras[static_cast<std::size_t>(c)].T_b_c;
      const Eigen::Isometry3d T_c_w = T_w_c.inverse();
      const CameraImage& im = img[static_cast<std::size_t>(c)];
      // Label pixels per id.
      std::map<uint16_t, cv::Rect> seen;
      for (int v = 0; v < im.label.rows; ++v)
        for (int u = 0; u < im.label.cols; ++u)
          if (const uint16_t id = im.label.at<uint16_t>(v, u)) seen[id] |= cv::Rect(u, v, 1, 1);
      for (const auto& [id, box] : seen) {
        const TrafficObject& o = world.traffic.objects()[id - 1u];
        moving_seen += o.moving;
        // Every labelled pixel lies in the projection of the object's 3D box.
        const ObjectPose pose = o.at(t);
        const Eigen::Vector2d fx(std::cos(pose.yaw), std::sin(pose.yaw)), fy(-fx.y(), fx.x());
        double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
        bool in_front = true;
        for (double a : {-0.5, 0.5})
          for (double b : {-0.5, 0.5})
            for (double h : {0.0, 1.0}) {
              const Eigen::Vector2d q = pose.center_w + a * o.size.x() * fx + b * o.size.y() * fy;
              const Eigen::Vector3d pc = T_c_w * Eigen::Vector3d(q.x(), q.y(), h * o.size.z());
              const auto px = renderer.model().project(pc);
              in_front = in_front && px;
              const Eigen::Vector2d uv = px.value_or(Eigen::Vector2d::Zero());
              u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x()), v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
            }
        if (!in_front) continue;
        EXPECT_GE(box.x, u0 - 3) << id;
        EXPECT_LE(box.x + box.width - 1, u1 + 3) << id;
        EXPECT_GE(box.y, v0 - 3) << id;
        EXPECT_LE(box.y + box.height - 1, v1 + 3) << id;
      }
      // Unoccluded vehicle faces: the label at the projected face centre is the object.
      for (const TrafficObject& o : world.traffic.objects()) {
        if (!o.moving || o.cls == ObjectClass::Person || o.cls == ObjectClass::Bicycle) continue;
        const ObjectPose pose = o.at(t);
        const Eigen::Vector3d fx(std::cos(pose.yaw), std::sin(pose.yaw), 0), fy(-fx.y(), fx.x(), 0);
        const Eigen::Vector3d centre(pose.center_w.x(), pose.center_w.y(), 0.5 * o.size.z());
        const Eigen::Vector3d to_cam = (T_w_c.translation() - centre).normalized();
        Eigen::Vector3d n = fx;
        for (const Eigen::Vector3d& cand : {Eigen::Vector3d(-fx), fy, Eigen::Vector3d(-fy)})
          if (cand.dot(to_cam) > n.dot(to_cam)) n = cand;
        const double half = std::abs(n.dot(fx)) > 0.5 ? 0.5 * o.size.x() : 0.5 * o.size.y();
        const Eigen::Vector3d p_c = T_c_w * (centre + half * n);
        const auto projected = renderer.model().project(p_c);
        if (!projected || p_c.z() > 60.0) continue;
        const Eigen::Vector2d& uv = *projected;
        const cv::Point px(static_cast<int>(std::round(uv.x())), static_cast<int>(std::round(uv.y())));
        if (px.x < 3 || px.y < 3 || px.x > im.label.cols - 4 || px.y > im.label.rows - 4) continue;
        if (std::abs(im.depth.at<float>(px) - p_c.z()) > 0.02 * p_c.z()) continue;  // hidden
        EXPECT_EQ(im.label.at<uint16_t>(px), o.id) << "t " << t << " cam " << c;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 5);
  EXPECT_GT(moving_seen, 10);
}

TEST(Camera, ColourImagesAndCutouts) {
  // A cutout for cars: an opaque disc on a transparent square.
  const TempDir dir("cutouts");
  cv::Mat rgba(100, 160, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  cv::circle(rgba, {80, 50}, 40, cv::Scalar(20, 30, 200, 255), cv::FILLED);
  cv::imwrite((dir / "car_1.png").string(), rgba);
  cv::imwrite((dir / "readme.txt.png").string(), rgba);  // another class prefix: ignored
  Scenario s;
  s.duration_s = 1.0;
  s.camera.color = true;
  s.traffic.cutout_dir = dir.string();
  const World world = buildWorld(s, 1);
  const TextureBank bank(world.grid, s.traffic.cutout_dir, true, 1);
  const ObjectTextures car = bank.object(ObjectClass::Car, 0);
  ASSERT_TRUE(car.side_left->hasAlpha());
  EXPECT_EQ(car.side_left->width(), 256);  // next power of two
  EXPECT_EQ(car.side_left->height(), 128);
  EXPECT_EQ(car.side_left->channels(), 3);
  EXPECT_EQ(car.side_left->alpha(0).at<uint8_t>(64, 128), 255);
  EXPECT_EQ(car.side_left->alpha(0).at<uint8_t>(2, 2), 0);
  EXPECT_FALSE(bank.object(ObjectClass::Bus, 0).side_left->hasAlpha()) << "procedural bus";

  StereoRenderer renderer(world);
  StereoRenderer::Workspace ws;
  std::array<CameraImage, 2> img;
  renderer.render(0.5, 5, img, ws);
  EXPECT_EQ(img[0].image.type(), CV_8UC3);
  EXPECT_EQ(img[0].label.type(), CV_16UC1);
  // Sky pixels are bluish: blue above red.
  const cv::Vec3b sky = img[0].image.at<cv::Vec3b>(2, 376);
  EXPECT_GT(sky[0], sky[2]);
  s.traffic.cutout_dir = (dir / "missing").string();
  EXPECT_THROW(TextureBank(world.grid, s.traffic.cutout_dir, true, 1), InputError);
}
