#pragma once
// The simulated stereo pair: pinhole cameras with radial-tangential distortion (OpenCV's
// convention), and their mounting on the body.
//
// Distortion of normalised coordinates (x, y), r^2 = x^2 + y^2:
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
// and pixel (u, v) = (fx x_d + cx, fy y_d + cy), pixel centres at integer coordinates.
//
// Mounting: the camera frame c has z along the optical axis, x right, y down. With the body
// x forward, y left, z up, the level camera has R_b_c = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]; it is
// then tilted down by pitch_deg about its x axis. cam0 (left) sits at p_b_c0, cam1 one baseline
// along cam0's +x axis (to the right), with the same orientation and intrinsics.
#include <vector>

#include <Eigen/Core>

#include "common/calibration.h"
#include "sim/scenario.h"

namespace canyon::sim {

struct PinholeRadtan {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  static PinholeRadtan fromSpec(const CameraSpec& spec);
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  /// Inverse of distort by Newton's method (to 1e-12 within the image).
  Eigen::Vector2d undistort(const Eigen::Vector2d& xd) const;
  /// Pixel of a point in the camera frame; false behind the camera.
  bool project(const Eigen::Vector3d& p_c, Eigen::Vector2d& uv) const;
};

/// T_b_c of cam0 (index 0) and cam1 (index 1).
Eigen::Isometry3d cameraPose(const CameraSpec& spec, int index);

/// calib.yaml entries of both cameras.
std::vector<CameraCalibration> stereoCalibration(const CameraSpec& spec);

}  // namespace canyon::sim
