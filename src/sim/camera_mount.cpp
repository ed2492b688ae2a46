#include "sim/camera_mount.h"

#include <cmath>

#include <Eigen/Geometry>

namespace canyon::sim {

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
