#include "sim/local_frame.h"

#include <cmath>

namespace canyon::sim {

double normalGravity(double lat, double h) {
  constexpr double kGammaE = 9.7803253359;        // m/s^2, normal gravity at the equator
  constexpr double kK = 0.00193185265241;         // Somigliana's constant
  constexpr double kM = 0.00344978650684;         // omega^2 a^2 b / GM
  const double s2 = std::sin(lat) * std::sin(lat);
  const double g0 = kGammaE * (1.0 + kK * s2) / std::sqrt(1.0 - kWgs84E2 * s2);
  return g0 * (1.0 - 2.0 / kWgs84A * (1.0 + kWgs84F + kM - 2.0 * kWgs84F * s2) * h + 3.0 * h * h / (kWgs84A * kWgs84A));
}

LocalFrame::LocalFrame(double lat_deg, double lon_deg, double h_m) {
  origin_ = {lat_deg * kDeg, lon_deg * kDeg, h_m};
  origin_e_ = geodeticToEcef(origin_);
  R_w_e_ = rotEcefToEnu(origin_.lat, origin_.lon);
  omega_ie_w_ = R_w_e_ * Eigen::Vector3d(0.0, 0.0, kOmegaEarth);
}

Eigen::Vector3d LocalFrame::gravity(const Eigen::Vector3d& p_w) const {
  const Geodetic g = ecefToGeodetic(toEcef(p_w));
  // Up of the ellipsoid normal at the point, in ECEF, then in w.
  const Eigen::Vector3d up_e(std::cos(g.lat) * std::cos(g.lon), std::cos(g.lat) * std::sin(g.lon), std::sin(g.lat));
  return -normalGravity(g.lat, g.h) * (R_w_e_ * up_e);
}

}  // namespace canyon::sim
