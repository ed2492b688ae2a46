#include "common/geodesy.h"

#include <algorithm>
#include <cmath>

namespace canyon {

Eigen::Vector3d geodeticToEcef(const Geodetic& g) {
  const double sl = std::sin(g.lat), cl = std::cos(g.lat);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sl * sl);
  return {(n + g.h) * cl * std::cos(g.lon), (n + g.h) * cl * std::sin(g.lon),
          (n * (1.0 - kWgs84E2) + g.h) * sl};
}

Geodetic ecefToGeodetic(const Eigen::Vector3d& p) {
  const double r2 = p.x() * p.x() + p.y() * p.y();
  double z = p.z(), zk = 0.0, v = kWgs84A;
  // Fixed-point iteration on z + N e^2 sin(lat); converges in a few steps.
  for (int i = 0; i < 20 && std::abs(z - zk) >= 1e-5; ++i) {
    zk = z;
    const double sinp = z / std::sqrt(r2 + z * z);
    v = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sinp * sinp);
    z = p.z() + v * kWgs84E2 * sinp;
  }
  Geodetic g;
  g.lat = r2 > 1e-12 ? std::atan(z / std::sqrt(r2)) : (p.z() > 0.0 ? kPi / 2 : -kPi / 2);
  g.lon = r2 > 1e-12 ? std::atan2(p.y(), p.x()) : 0.0;
  g.h = std::sqrt(r2 + z * z) - v;
  return g;
}

Eigen::Matrix3d rotEcefToEnu(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -so, co, 0.0, -sl * co, -sl * so, cl, cl * co, cl * so, sl;
  return r;
}

Eigen::Vector3d ecefToEnu(const Eigen::Vector3d& p_e, const Eigen::Vector3d& origin_e) {
  const Geodetic g = ecefToGeodetic(origin_e);
  return rotEcefToEnu(g.lat, g.lon) * (p_e - origin_e);
}

Eigen::Vector3d enuToEcef(const Eigen::Vector3d& enu, const Eigen::Vector3d& origin_e) {
  const Geodetic g = ecefToGeodetic(origin_e);
  return origin_e + rotEcefToEnu(g.lat, g.lon).transpose() * enu;
}

AzEl azimuthElevation(const Eigen::Vector3d& rx_e, const Eigen::Vector3d& sat_e) {
  const Geodetic g = ecefToGeodetic(rx_e);
  const Eigen::Vector3d d = rotEcefToEnu(g.lat, g.lon) * (sat_e - rx_e).normalized();
  AzEl ae;
  ae.az = std::atan2(d.x(), d.y());
  if (ae.az < 0.0) ae.az += 2.0 * kPi;
  ae.el = std::asin(std::clamp(d.z(), -1.0, 1.0));
  return ae;
}

}  // namespace canyon
