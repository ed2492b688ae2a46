#include "sim/camera_render.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "sim/random.h"

namespace canyon::sim {
namespace {

constexpr double kNear = 0.05;  // m, near clipping plane

// Sutherland-Hodgman against z >= kNear.
int clipNear(const std::array<Eigen::Vector3d, 4>& in, std::array<Eigen::Vector3d, 8>& out) {
  int n = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d& a = in[k];
    const Eigen::Vector3d& b = in[(k + 1) % 4];
    const bool ia = a.z() >= kNear, ib = b.z() >= kNear;
    if (ia) out[static_cast<std::size_t>(n++)] = a;
    if (ia != ib) out[static_cast<std::size_t>(n++)] = a + (kNear - a.z()) / (b.z() - a.z()) * (b - a);
  }
  return n;
}

}  // namespace

StereoRenderer::StereoRenderer(const World& world) : world_(world), color_(world.scenario.camera.color) {
  const CameraSpec& cam = world.scenario.camera;
  textures_ = std::make_unique<TextureBank>(world.grid, world.scenario.traffic.cutout_dir, color_, world.scenario.city.seed);
  scene_ = std::make_unique<Scene>(world, *textures_);
  model_ = vision::CameraModel::fromCalibration(world.calibration.cameras[0]);
  for (int k = 0; k < 2; ++k) T_b_c_[k] = world.calibration.cameras[static_cast<std::size_t>(k)].T_b_c;

  // Undistortion map: output pixel -> undistorted canvas point.
  cv::Mat mx(cam.height, cam.width, CV_32F), my(cam.height, cam.width, CV_32F);
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector2d x = model_.pixelToNormalized({u, v});
      const double uc = cam.fx * x.x() + cam.cx, vc = cam.fy * x.y() + cam.cy;
      mx.at<float>(v, u) = static_cast<float>(uc), my.at<float>(v, u) = static_cast<float>(vc);
      u0 = std::min(u0, uc), u1 = std::max(u1, uc), v0 = std::min(v0, vc), v1 = std::max(v1, vc);
    }
  const int ox = static_cast<int>(std::floor(u0)) - 2, oy = static_cast<int>(std::floor(v0)) - 2;
  canvas_size_ = {static_cast<int>(std::ceil(u1)) - ox + 3, static_cast<int>(std::ceil(v1)) - oy + 3};
  ccx_ = cam.cx - ox, ccy_ = cam.cy - oy;
  mx -= ox, my -= oy;
  // Canvas columns the warp reads, per row (the bilinear taps, one pixel of margin).
  row_lo_.assign(static_cast<std::size_t>(canvas_size_.height), canvas_size_.width);
  row_hi_.assign(static_cast<std::size_t>(canvas_size_.height), -1);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const int x0 = static_cast<int>(std::floor(mx.at<float>(v, u))), y0 = static_cast<int>(std::floor(my.at<float>(v, u)));
      for (int y = std::max(0, y0 - 1); y <= std::min(canvas_size_.height - 1, y0 + 2); ++y) {
        auto& lo = row_lo_[static_cast<std::size_t>(y)];
        auto& hi = row_hi_[static_cast<std::size_t>(y)];
        lo = std::min(lo, std::max(0, x0 - 1)), hi = std::max(hi, std::min(canvas_size_.width - 1, x0 + 2));
      }
    }
  cv::convertMaps(mx, my, map_fixed_, map_frac_, CV_16SC2, false);
  cv::Mat unused;
  cv::convertMaps(mx, my, map_nearest_, unused, CV_16SC2, true);

  // Sky: brighter towards the horizon.
  const double horizon = ccy_ - cam.fy * std::tan(cam.pitch_deg * kDeg);
  sky_ = cv::Mat(canvas_size_, color_ ? CV_8UC3 : CV_8UC1);
  for (int v = 0; v < canvas_size_.height; ++v) {
    const double k = std::clamp(static_cast<double>(v) / std::max(1.0, horizon), 0.0, 1.0);
    const cv::Scalar c = color_ ? cv::Scalar(225 + 20 * k, 185 + 40 * k, 150 + 60 * k) : cv::Scalar(180 + 50 * k);
    sky_.row(v).setTo(c);
  }
  // Noise field, larger than the image so that frames take different windows.
  if (cam.noise_dn > 0.0) {
    noise_ = cv::Mat(cam.height + 256, cam.width + 256, CV_16SC(color_ ? 3 : 1));
    cv::RNG rng(deriveSeed(world.seed, "camera-noise-field"));
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, cam.noise_dn);
  }
}

void StereoRenderer::collect(const std::vector<SceneQuad>& quads, const Eigen::Isometry3d& T_w_c,
                             std::vector<RasterFace>& faces) const {
  const Eigen::Vector3d C = T_w_c.translation();
  const Eigen::Matrix3d R_c_w = T_w_c.linear().transpose();
  const double fx = model_.fx(), fy = model_.fy(), range = world_.scenario.camera.max_range_m;
  const double right = canvas_size_.width - 0.5 - ccx_, left = -0.5 - ccx_;
  const double bottom = canvas_size_.height - 0.5 - ccy_, top = -0.5 - ccy_;
  Eigen::Matrix3d K;
  K << fx, 0, ccx_, 0, fy, ccy_, 0, 0, 1;
  for (const SceneQuad& q : quads) {
    const Eigen::Vector3d d = C - q.o;
    if (q.n.dot(d) <= 1e-9) continue;  // seen from behind
    const double a = std::clamp(d.dot(q.eu), 0.0, q.lu), b = std::clamp(d.dot(q.ev), 0.0, q.lv);
    const double dist = (d - a * q.eu - b * q.ev).norm();
    if (dist > range) continue;
    const std::array<Eigen::Vector3d, 4> P = {R_c_w * (q.o - C), R_c_w * (q.o + q.lu * q.eu - C),
                                              R_c_w * (q.o + q.lu * q.eu + q.lv * q.ev - C), R_c_w * (q.o + q.lv * q.ev - C)};
    // All corners beyond one plane of the view pyramid: invisible.
    int out_near = 0, out_l = 0, out_r = 0, out_t = 0, out_b = 0;
    for (const auto& p : P) {
      out_near += p.z() < kNear;
      out_r += fx * p.x() > right * p.z();
      out_l += fx * p.x() < left * p.z();
      out_b += fy * p.y() > bottom * p.z();
      out_t += fy * p.y() < top * p.z();
    }
    if (out_near == 4 || out_r == 4 || out_l == 4 || out_b == 4 || out_t == 4) continue;
    std::array<Eigen::Vector3d, 8> clipped;
    const int n = clipNear(P, clipped);
    if (n < 3) continue;
    RasterFace f;
    f.n = n;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d& p = clipped[static_cast<std::size_t>(k)];
      f.poly[static_cast<std::size_t>(k)] = {fx * p.x() / p.z() + ccx_, fy * p.y() / p.z() + ccy_};
    }
    Eigen::Matrix3d A;
    A.col(0) = R_c_w * q.eu, A.col(1) = R_c_w * q.ev, A.col(2) = P[0];
    Eigen::Matrix3d D;
    D << q.su, 0, q.s0, 0, q.sv, q.t0, 0, 0, 1;
    f.M = D * (K * A).inverse();
    f.tex = q.tex;
    f.gain = q.gain;
    f.label = q.label;
    f.near_depth = dist;
    faces.push_back(f);
  }
}

void StereoRenderer::renderCamera(int cam, const Eigen::Isometry3d& T_w_c, const std::vector<SceneQuad>& objects,
                                  int64_t frame_index, CameraImage& out, Workspace& ws, bool depth) const {
  Canvas& c = ws.canvas;
  if (c.image.size() != canvas_size_ || c.image.type() != sky_.type()) {
    c.image.create(canvas_size_, sky_.type());
    c.inv_depth.create(canvas_size_, CV_32F);
    c.label.create(canvas_size_, CV_16U);
    c.row_lo = row_lo_, c.row_hi = row_hi_;
  }
  sky_.copyTo(c.image);
  c.inv_depth.setTo(0.0f);
  c.label.setTo(0);
  ws.faces.clear();
  collect(scene_->staticQuads(), T_w_c, ws.faces);
  collect(objects, T_w_c, ws.faces);
  std::stable_sort(ws.faces.begin(), ws.faces.end(),
                   [](const RasterFace& a, const RasterFace& b) { return a.near_depth < b.near_depth; });
  for (const RasterFace& f : ws.faces) rasterize(f, c);

  cv::remap(c.image, out.image, map_fixed_, map_frac_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(c.label, out.label, map_nearest_, cv::Mat(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  if (depth) {
    cv::remap(c.inv_depth, ws.warped_depth, map_nearest_, cv::Mat(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
    out.depth.create(ws.warped_depth.size(), CV_32F);
    for (int v = 0; v < out.depth.rows; ++v)
      for (int u = 0; u < out.depth.cols; ++u) {
        const float w = ws.warped_depth.at<float>(v, u);
        out.depth.at<float>(v, u) = w > 0.0f ? 1.0f / w : 0.0f;
      }
  }
  if (!noise_.empty()) {
    Rng r(deriveSeed(world_.seed, "camera-noise", static_cast<uint64_t>(frame_index) * 2 + static_cast<uint64_t>(cam)));
    const cv::Rect win(r.uniformInt(0, noise_.cols - out.image.cols), r.uniformInt(0, noise_.rows - out.image.rows),
                       out.image.cols, out.image.rows);
    cv::add(out.image, noise_(win), out.image, cv::noArray(), out.image.type());
  }
}

void StereoRenderer::render(double t, int64_t frame_index, std::array<CameraImage, 2>& out, Workspace& ws,
                            bool depth) const {
  const BodyState b = world_.trajectory.at(t);
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
  T_w_b.linear() = b.R_w_b;
  T_w_b.translation() = b.p_w_b;
  ws.objects.clear();
  scene_->objectQuads(t, b.p_w_b, world_.scenario.camera.max_range_m, ws.objects);
  for (int k = 0; k < 2; ++k)
    renderCamera(k, T_w_b * T_b_c_[k], ws.objects, frame_index, out[static_cast<std::size_t>(k)], ws, depth);
}

}  // namespace canyon::sim
