#pragma once
// The world frame w of the simulator: East-North-Up at the scenario origin, fixed to the Earth.
// Converts positions to ECEF and gives the two Earth quantities the IMU sees in w:
//  - omega_ie_w: Earth rotation rate, R_w_e (0, 0, omega_ie) = omega_ie (0, cos lat0, sin lat0),
//    constant because w does not move against the Earth;
//  - gravity_w(p): normal gravity at the point p, pointing down the ellipsoid normal at that
//    point (not at the origin: a kilometre away the two differ by 0.009 deg), with magnitude
//    Somigliana's formula with the second-order height correction (NIMA TR8350.2, eq. 4-1, 4-3):
//      gamma(lat) = gamma_e (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat)
//      gamma(lat, h) = gamma(lat) (1 - 2/a (1 + f + m - 2 f sin^2 lat) h + 3 h^2 / a^2)
#include <Eigen/Core>

#include "common/geodesy.h"

namespace canyon::sim {

/// Normal gravity magnitude (m/s^2) at geodetic latitude (rad) and ellipsoidal height (m).
double normalGravity(double lat, double h);

class LocalFrame {
 public:
  LocalFrame() : LocalFrame(0.0, 0.0, 0.0) {}
  LocalFrame(double lat_deg, double lon_deg, double h_m);

  const Eigen::Vector3d& originEcef() const { return origin_e_; }
  const Eigen::Matrix3d& R_w_e() const { return R_w_e_; }
  const Geodetic& origin() const { return origin_; }

  Eigen::Vector3d toEcef(const Eigen::Vector3d& p_w) const { return origin_e_ + R_w_e_.transpose() * p_w; }
  Eigen::Vector3d fromEcef(const Eigen::Vector3d& p_e) const { return R_w_e_ * (p_e - origin_e_); }
  Eigen::Vector3d vecToEcef(const Eigen::Vector3d& v_w) const { return R_w_e_.transpose() * v_w; }

  /// Earth rotation rate in w, rad/s.
  const Eigen::Vector3d& omegaIe() const { return omega_ie_w_; }
  /// Normal gravity vector at p_w (m/s^2) in w.
  Eigen::Vector3d gravity(const Eigen::Vector3d& p_w) const;

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_e_;
  Eigen::Matrix3d R_w_e_;
  Eigen::Vector3d omega_ie_w_;
};

}  // namespace canyon::sim
