#pragma once
// Frame-to-frame tracking of corner features in one camera (the left one of the stereo pair).
//
// Per frame: pyramidal Lucas-Kanade from the previous frame, started at the previous position
// or, given the gyro's rotation R_c1_c0, at the position predicted for a point at infinity
// (uv1 = pi(R_c1_c0 pi^-1(uv0)), exact for distant points and a good start for near ones);
// a forward-backward check (track back and require the start point within fb_threshold_px),
// which removes most drift on occlusion boundaries; optional RANSAC with the fundamental
// matrix on undistorted pixels. Then new corners (Shi-Tomasi, goodFeaturesToTrack) fill the
// cells of a grid that hold fewer than their share, at min_distance_px from every tracked
// feature, so features stay spread over the image. Ids are unique for the tracker's life.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision/camera_model.h"

namespace canyon::vision {

struct TrackerOptions {
  int max_features = 200;         ///< target count of tracked features
  int grid_cols = 8;              ///< detection grid; each cell may hold max_features / cells
  int grid_rows = 5;
  double min_distance_px = 20.0;  ///< between features, px
  double quality_level = 0.01;    ///< Shi-Tomasi corner strength relative to the image's best
  int border_px = 10;             ///< features this close to the border are dropped, px
  int klt_window_px = 21;         ///< LK window side, px
  int klt_levels = 3;             ///< pyramid levels above the base image
  int klt_iterations = 30;
  double fb_threshold_px = 0.5;   ///< forward-backward error limit, px
  bool ransac = true;             ///< reject tracks inconsistent with a fundamental matrix
  double ransac_threshold_px = 1.0;    ///< epipolar distance for RANSAC inliers, px
  double ransac_confidence = 0.99;
  double ransac_min_flow_px = 1.0;     ///< below this median flow F is undetermined: no RANSAC
};

/// One feature as seen in the current frame.
struct Track {
  uint64_t id = 0;
  cv::Point2f px;       ///< pixel in the current frame (distorted, as in the image)
  cv::Point2f prev_px;  ///< pixel in the previous frame; equals px for a new feature
  Eigen::Vector2d xn = Eigen::Vector2d::Zero();  ///< undistorted normalised coordinates
  int length = 1;       ///< frames in which the feature has been seen, this one included
};

struct TrackerStats {
  int previous = 0;        ///< tracks going into the frame
  int klt_lost = 0;        ///< LK failed or left the image
  int fb_rejected = 0;     ///< forward-backward error too large
  int ransac_inliers = 0;  ///< tracked features consistent with F (0 when RANSAC did not run)
  int ransac_outliers = 0;
  int detected = 0;        ///< new features
  bool ransac_ran = false;
};

class FeatureTracker {
 public:
  explicit FeatureTracker(CameraModel camera, TrackerOptions options = {});

  /// trackExisting + replenish. image: CV_8UC1 of the camera's size.
  const std::vector<Track>& track(const cv::Mat& image,
                                  const std::optional<Eigen::Matrix3d>& R_c1_c0 = std::nullopt,
                                  const cv::Mat& detect_mask = {});
  /// Tracks the features of the previous frame into image (KLT, forward-backward, RANSAC).
  /// R_c1_c0 rotates previous-camera coordinates into the current camera (p_c1 = R_c1_c0 p_c0).
  void trackExisting(const cv::Mat& image, const std::optional<Eigen::Matrix3d>& R_c1_c0 = std::nullopt);
  /// Removes tracks, e.g. those the dynamic filter rejected, so they are not tracked further.
  void drop(const std::vector<uint64_t>& ids);
  /// Detects new features in grid cells below their share; detect_mask (CV_8U, optional):
  /// nonzero where new features may start.
  void replenish(const cv::Mat& detect_mask = {});
  void reset();

  const std::vector<Track>& tracks() const { return tracks_; }
  const TrackerStats& stats() const { return stats_; }
  /// Image pyramid of the current frame (cv::buildOpticalFlowPyramid layout), for reuse by the
  /// stereo matcher.
  const std::vector<cv::Mat>& pyramid() const { return pyramid_; }
  const CameraModel& camera() const { return camera_; }
  const TrackerOptions& options() const { return options_; }

 private:
  void ransacReject();

  CameraModel camera_;
  TrackerOptions options_;
  std::vector<Track> tracks_;
  std::vector<cv::Mat> pyramid_, prev_pyramid_;
  cv::Mat image_;
  TrackerStats stats_;
  uint64_t next_id_ = 0;
};

/// Builds the LK pyramid used by the tracker and the stereo matcher.
std::vector<cv::Mat> buildPyramid(const cv::Mat& image, int window_px, int levels);

}  // namespace canyon::vision
