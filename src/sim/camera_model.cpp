#include "sim/camera_model.h"

#include <cmath>

#include <Eigen/LU>

namespace canyon::sim {

PinholeRadtan PinholeRadtan::fromSpec(const CameraSpec& s) {
  PinholeRadtan m;
  m.fx = s.fx, m.fy = s.fy, m.cx = s.cx, m.cy = s.cy;
  const auto& d = s.distortion;
  m.k1 = d.size() > 0 ? d[0] : 0.0;
  m.k2 = d.size() > 1 ? d[1] : 0.0;
  m.p1 = d.size() > 2 ? d[2] : 0.0;
  m.p2 = d.size() > 3 ? d[3] : 0.0;
  m.k3 = d.size() > 4 ? d[4] : 0.0;
  return m;
}

Eigen::Vector2d PinholeRadtan::distort(const Eigen::Vector2d& p) const {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x), y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d PinholeRadtan::undistort(const Eigen::Vector2d& xd) const {
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d e = distort(x) - xd;
    if (e.norm() < 1e-14) break;
    // Numerical Jacobian: this runs once per pixel when the maps are built, not per frame.
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distort(x + Eigen::Vector2d(h, 0)) - distort(x - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) = (distort(x + Eigen::Vector2d(0, h)) - distort(x - Eigen::Vector2d(0, h))) / (2 * h);
    x -= J.inverse() * e;
  }
  return x;
}

bool PinholeRadtan::project(const Eigen::Vector3d& p, Eigen::Vector2d& uv) const {
  if (p.z() <= 1e-9) return false;
  const Eigen::Vector2d d = distort(p.head<2>() / p.z());
  uv = {fx * d.x() + cx, fy * d.y() + cy};
  return true;
}

Eigen::Isometry3d cameraPose(const CameraSpec& s, int index) {
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  // Tilting the optical axis down is a rotation by -pitch about the camera's x axis.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-s.pitch_deg * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = level * tilt;
  T.translation() = s.p_b_c0 + (index == 1 ? Eigen::Vector3d(T.linear() * Eigen::Vector3d(s.baseline_m, 0, 0))
                                           : Eigen::Vector3d::Zero());
  return T;
}

std::vector<CameraCalibration> stereoCalibration(const CameraSpec& s) {
  std::vector<CameraCalibration> out;
  for (int k = 0; k < 2; ++k) {
    CameraCalibration c;
    c.name = k == 0 ? "cam0" : "cam1";
    c.width = s.width, c.height = s.height;
    c.model = "pinhole", c.distortion = "radtan";
    c.fx = s.fx, c.fy = s.fy, c.cx = s.cx, c.cy = s.cy;
    c.dist = s.distortion;
    c.T_b_c = cameraPose(s, k);
    c.rate_hz = s.rate_hz;
    c.time_offset_s = 0.0;
    out.push_back(c);
  }
  return out;
}

}  // namespace canyon::sim
