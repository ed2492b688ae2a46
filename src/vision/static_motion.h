#pragma once
// Metric camera motion from the static features' stereo points: PnP-RANSAC of their previous
// stereo points P0 against their current undistorted observations x1, x1 ~ R P0 + t.
// Shared by the dynamic filter's reprojection test and the front-end's motion chain
// (frontend.h: the long-baseline test composes these two-frame motions).
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "vision/dynamic_filter.h"

namespace canyon::vision {

struct StaticMotion {
  Eigen::Isometry3d T_c1_c0 = Eigen::Isometry3d::Identity();
  int inliers = 0;
};

/// PnP over the features `idx` of `in` that have p_prev_c. threshold_n: RANSAC inlier
/// distance in normalised units (px / f). nullopt with fewer than min_points stereo points, a
/// failed RANSAC, fewer than min_points inliers or inliers under half the points.
std::optional<StaticMotion> estimateStaticMotion(const std::vector<FilterFeature>& in,
                                                 const std::vector<std::size_t>& idx, double threshold_n,
                                                 double confidence, int min_points);

}  // namespace canyon::vision
