#pragma once
// The ego vehicle's motion: a smooth planar path through the waypoints (planar_path.h) driven with
// a smooth speed profile (speed_profile.h), at a constant height above the flat ground.
//
// Frames: world w = ENU at the scenario origin (fixed to the Earth); body b = IMU frame with
// x forward, y left, z up. The vehicle stays level, so R_w_b is a rotation about z_w by the path
// heading theta. With T = (cos theta, sin theta, 0), N = (-sin theta, cos theta, 0):
//   p_w_b = (path(s), body_height)      v_w_b = s' T      a_w_b = s'' T + s'^2 kappa N
//   w_wb_b = (0, 0, kappa s')           dw_wb_b = (0, 0, dkappa/ds s'^2 + kappa s'')
// Position is C2 in time (continuous acceleration) and so are the rates.
#include <vector>

#include <Eigen/Core>

#include "sim/planar_path.h"
#include "sim/scenario.h"
#include "sim/speed_profile.h"

namespace canyon::sim {

struct BodyState {
  double t = 0.0;                                    ///< s since the scenario start
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();   ///< m
  Eigen::Vector3d v_w_b = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d a_w_b = Eigen::Vector3d::Zero();   ///< m/s^2, second derivative of p_w_b
  Eigen::Matrix3d R_w_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_wb_b = Eigen::Vector3d::Zero();  ///< rad/s, body rate against w, body axes
  Eigen::Vector3d dw_wb_b = Eigen::Vector3d::Zero(); ///< rad/s^2
  double s = 0.0;                                    ///< m along the path
};

class VehicleTrajectory {
 public:
  /// Metres before a turning corner where a stop at that corner is made.
  static constexpr double kStopBeforeTurn_m = 4.0;

  VehicleTrajectory() = default;
  /// Needs spec.waypoints (at least two). Throws std::invalid_argument for impossible geometry.
  explicit VehicleTrajectory(const TrajectorySpec& spec);

  BodyState at(double t) const;
  /// Time the vehicle reaches the last waypoint (it stands there afterwards), s.
  double arrivalTime() const { return profile_.arrivalTime(); }
  const PlanarPath& path() const { return path_; }
  const SpeedProfile& profile() const { return profile_; }

 private:
  PlanarPath path_;
  SpeedProfile profile_;
  double height_ = 0.0;
};

}  // namespace canyon::sim
