#pragma once
// Pinhole camera with radial-tangential (Brown-Conrady, OpenCV order k1 k2 p1 p2 [k3]) or
// equidistant (Kannala-Brandt, OpenCV fisheye order k1 k2 k3 k4) distortion.
//
// Frames and coordinates:
//   p_c = (X, Y, Z)    point in the camera frame c (x right, y down, z along the optical axis), m
//   xn  = (X/Z, Y/Z)   undistorted normalised image coordinates
//   xd  = D(xn)        distorted normalised coordinates
//   uv  = (fx xd.x + cx, fy xd.y + cy)   pixel
// radtan:      r2 = |xn|^2, g = 1 + k1 r2 + k2 r2^2 + k3 r2^3
//              xd = g xn + (2 p1 x y + p2 (r2 + 2 x^2),  p1 (r2 + 2 y^2) + 2 p2 x y)
// equidistant: r = |xn|, theta = atan(r), theta_d = theta (1 + k1 t2 + k2 t2^2 + k3 t2^3 + k4 t2^4),
//              t2 = theta^2, xd = (theta_d / r) xn
// These are the models of cv::projectPoints and cv::fisheye::projectPoints (tests check both).
// Undistortion inverts D by Gauss-Newton on the analytic 2x2 Jacobian, started at xd; it
// converges in a few iterations for the moderate distortion of navigation cameras.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/calibration.h"

namespace canyon::vision {

enum class DistortionModel { kNone, kRadTan, kEquidistant };

class CameraModel {
 public:
  CameraModel() = default;
  /// coeffs: radtan 4 or 5 values (k1 k2 p1 p2 [k3]); equidistant 4 (k1..k4); none: empty.
  /// Throws std::invalid_argument for a wrong coefficient count or non-positive focal length.
  CameraModel(int width, int height, double fx, double fy, double cx, double cy,
              DistortionModel model, std::vector<double> coeffs);
  /// From a calib.yaml entry; model must be "pinhole", distortion "radtan", "equidistant" or
  /// "none". Throws std::invalid_argument naming the camera otherwise.
  static CameraModel fromCalibration(const CameraCalibration& c);

  /// Pixel of a camera-frame point; nullopt behind the camera (Z <= kMinDepth).
  /// J_uv_p (optional): d(uv)/d(p_c), 2x3.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_c,
                                         Eigen::Matrix<double, 2, 3>* J_uv_p = nullptr) const;
  /// Pixel of undistorted normalised coordinates; J_uv_xn (optional): d(uv)/d(xn), 2x2.
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xn,
                                    Eigen::Matrix2d* J_uv_xn = nullptr) const;
  /// Inverse of normalizedToPixel (undistortion).
  Eigen::Vector2d pixelToNormalized(const Eigen::Vector2d& uv) const;
  /// Unit bearing of a pixel in the camera frame.
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv) const;

  /// Batch undistortion to normalised coordinates (the front-end's hot path).
  std::vector<Eigen::Vector2d> undistortPoints(const std::vector<cv::Point2f>& uv) const;
  /// Undistorted pixel: K * xn. This is where the fundamental matrix and epipolar distances
  /// in pixels live, so that distortion does not bend the epipolar lines.
  Eigen::Vector2d pixelToUndistortedPixel(const Eigen::Vector2d& uv) const;

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  DistortionModel distortionModel() const { return model_; }
  const std::vector<double>& coeffs() const { return coeffs_; }
  cv::Matx33d cameraMatrix() const { return {fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1}; }

  static constexpr double kMinDepth = 1e-6;  ///< m, points nearer the image plane don't project

 private:
  /// xd = D(xn) with J = d(xd)/d(xn).
  Eigen::Vector2d distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const;

  int width_ = 0, height_ = 0;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  DistortionModel model_ = DistortionModel::kNone;
  std::vector<double> coeffs_;
};

}  // namespace canyon::vision
