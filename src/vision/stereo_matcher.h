#pragma once
// Left-to-right matching of tracked features for depth.
//
// Each left feature is tracked into the right image by pyramidal LK (started at the same pixel,
// or at a caller's guess such as last frame's disparity), tracked back to the left image
// (forward-backward check), and checked against the stereo geometry in rectified coordinates:
// with the baseline t_c0_c1 (right camera origin in the left frame), the rectifying rotation
// R_r_c0 has rows e1 = t/|t|, e2 = (z x e1)/|z x e1|, e3 = e1 x e2 and R_r_c1 = R_r_c0 R_c0_c1;
// a bearing b in camera i maps to rectified normalised coordinates (R_r_ci b) projected on
// z = 1. For a true match the rectified rows agree (|dy| = f |y_l - y_r| small, f = left fy)
// and the disparity d = f (x_l - x_r) is positive; then Z_r = f |t| / d and
// p_c0 = R_r_c0^T Z_r (x_l, y_l, 1). For an already rectified pair (KITTI) R_r_c0 = I and dy
// is the row difference in pixels. Depth noise: sigma_Z = Z^2 sigma_d / (f |t|).
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vision/camera_model.h"

namespace canyon::vision {

struct StereoOptions {
  int klt_window_px = 21;
  int klt_levels = 3;               ///< at most the levels of the left pyramid given to match()
  double fb_threshold_px = 1.0;     ///< right-to-left back-tracking error limit, px
  int border_px = 5;                ///< right matches nearer the border are dropped (LK's window
                                    ///< runs off the image there and biases the match), px
  double max_epipolar_px = 1.5;     ///< |dy| limit in rectified pixels
  double min_disparity_px = 0.5;    ///< below: too far for a depth (or a wrong match), px
  double max_depth_m = 150.0;       ///< depths beyond are dropped, m
  double min_depth_m = 0.3;         ///< nearer is implausible for the rig, m
  double disparity_sigma_px = 0.5;  ///< disparity noise for sigma_Z, px
};

enum class StereoReject { kNone, kKlt, kForwardBackward, kEpipolar, kDisparity, kDepthRange };

struct StereoMatch {
  bool valid = false;
  StereoReject reject = StereoReject::kKlt;
  cv::Point2f px_right;                                 ///< right pixel (distorted)
  Eigen::Vector2d xn_right = Eigen::Vector2d::Zero();   ///< right undistorted normalised
  double dy_px = 0.0;                                   ///< rectified row difference, px
  double disparity_px = 0.0;                            ///< rectified, px
  double depth_m = 0.0;                                 ///< z of p_c0, m
  double depth_sigma_m = 0.0;
  Eigen::Vector3d p_c0 = Eigen::Vector3d::Zero();       ///< point in the left camera frame, m
};

class StereoMatcher {
 public:
  /// T_c0_c1 maps right-camera points into the left camera frame (p_c0 = T_c0_c1 p_c1).
  StereoMatcher(CameraModel left, CameraModel right, const Eigen::Isometry3d& T_c0_c1,
                StereoOptions options = {});

  /// left_pyramid: the left image's LK pyramid (FeatureTracker::pyramid() or buildPyramid);
  /// right_image: CV_8UC1. right_guess (optional, same size as left_px): LK start points.
  std::vector<StereoMatch> match(const std::vector<cv::Mat>& left_pyramid, const cv::Mat& right_image,
                                 const std::vector<cv::Point2f>& left_px,
                                 const std::vector<cv::Point2f>* right_guess = nullptr) const;

  /// Rectified normalised coordinates of an undistorted normalised left / right point.
  Eigen::Vector2d rectifyLeft(const Eigen::Vector2d& xn_c0) const;
  Eigen::Vector2d rectifyRight(const Eigen::Vector2d& xn_c1) const;
  double baseline() const { return baseline_m_; }
  double focal() const { return left_.fy(); }
  const Eigen::Matrix3d& R_r_c0() const { return R_r_c0_; }
  const CameraModel& left() const { return left_; }
  const CameraModel& right() const { return right_; }

 private:
  CameraModel left_, right_;
  StereoOptions options_;
  Eigen::Matrix3d R_r_c0_, R_r_c1_;
  double baseline_m_ = 0.0;
};

}  // namespace canyon::vision
