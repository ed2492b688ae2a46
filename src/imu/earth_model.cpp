#include "imu/earth_model.h"

#include <cmath>

namespace canyon::imu {
namespace {
// WGS-84 normal gravity constants (NIMA TR8350.2, table 3.4).
constexpr double kGammaE = 9.7803253359;          // equatorial normal gravity, m/s^2
constexpr double kSomiglianaK = 0.00193185265241;  // k = b gamma_p / (a gamma_e) - 1
constexpr double kM = 0.00344978650684;            // m = omega^2 a^2 b / GM
}  // namespace

double normalGravity(double lat, double h) {
  const double s2 = std::sin(lat) * std::sin(lat);
  const double g0 = kGammaE * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kWgs84E2 * s2);
  return g0 * (1.0 - 2.0 / kWgs84A * (1.0 + kWgs84F + kM - 2.0 * kWgs84F * s2) * h +
               3.0 * h * h / (kWgs84A * kWgs84A));
}

LocalLevelFrame::LocalLevelFrame(const Geodetic& origin)
    : origin_(origin),
      origin_e_(geodeticToEcef(origin)),
      R_w_e_(rotEcefToEnu(origin.lat, origin.lon)),
      omega_ie_w_(R_w_e_ * Eigen::Vector3d(0.0, 0.0, kOmegaEarth)) {}

Eigen::Vector3d LocalLevelFrame::gravity(const Eigen::Vector3d& p_w) const {
  const Geodetic g = ecefToGeodetic(toEcef(p_w));
  // Down along the ellipsoid normal at p: -(up at p), expressed in w.
  const Eigen::Vector3d up_e = rotEcefToEnu(g.lat, g.lon).row(2).transpose();
  return -normalGravity(g.lat, g.h) * (R_w_e_ * up_e);
}

}  // namespace canyon::imu
