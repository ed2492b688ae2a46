#pragma once
// The navigation frame of the IMU module: w = East-North-Up at a fixed origin, fixed to the
// Earth (the same frame as the simulator's world frame and the TUM output, docs/imu.md).
// Because w does not move against the Earth, two constants describe the Earth in it:
//  - Omega_w = omega_ie (0, cos lat0, sin lat0): Earth rotation rate, constant in w;
//  - g_w(p): normal gravity (gravitation plus centrifugal) at the point p, along the ellipsoid
//    normal at p (not at the origin), with Somigliana's magnitude and the second-order height
//    correction (NIMA TR8350.2, eq. 4-1 and 4-3):
//      gamma(lat)    = gamma_e (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat)
//      gamma(lat, h) = gamma(lat) (1 - 2/a (1 + f + m - 2 f sin^2 lat) h + 3 h^2 / a^2)
#include <Eigen/Core>

#include "common/geodesy.h"

namespace canyon::imu {

/// Normal gravity magnitude (m/s^2) at geodetic latitude (rad) and ellipsoidal height (m).
double normalGravity(double lat, double h);

class LocalLevelFrame {
 public:
  LocalLevelFrame() : LocalLevelFrame(Geodetic{}) {}
  explicit LocalLevelFrame(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  const Eigen::Vector3d& originEcef() const { return origin_e_; }
  const Eigen::Matrix3d& R_w_e() const { return R_w_e_; }

  /// Earth rotation rate expressed in w, rad/s.
  const Eigen::Vector3d& omegaIe() const { return omega_ie_w_; }
  /// Normal gravity vector at p_w (m/s^2), in w.
  Eigen::Vector3d gravity(const Eigen::Vector3d& p_w) const;

  Eigen::Vector3d toEcef(const Eigen::Vector3d& p_w) const { return origin_e_ + R_w_e_.transpose() * p_w; }
  Eigen::Vector3d fromEcef(const Eigen::Vector3d& p_e) const { return R_w_e_ * (p_e - origin_e_); }
  /// A vector (velocity, direction) of w in ECEF.
  Eigen::Vector3d vecToEcef(const Eigen::Vector3d& v_w) const { return R_w_e_.transpose() * v_w; }

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_e_;
  Eigen::Matrix3d R_w_e_;
  Eigen::Vector3d omega_ie_w_;
};

}  // namespace canyon::imu
