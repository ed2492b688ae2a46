#include "solution/solution.h"

#include "common/geodesy.h"

namespace canyon {

const char* qualityName(Quality q) {
  switch (q) {
    case Quality::None: return "none";
    case Quality::Fixed: return "fixed";
    case Quality::Float: return "float";
    case Quality::Sbas: return "sbas";
    case Quality::Dgnss: return "dgnss";
    case Quality::Single: return "single";
    case Quality::Ppp: return "ppp";
    case Quality::DeadReckoning: return "dead-reckoning";
  }
  return "none";
}

Eigen::Matrix3d covEcefToEnu(const Eigen::Matrix3d& cov_ecef, double lat, double lon) {
  const Eigen::Matrix3d r = rotEcefToEnu(lat, lon);
  return r * cov_ecef * r.transpose();
}

Eigen::Matrix3d covEnuToEcef(const Eigen::Matrix3d& cov_enu, double lat, double lon) {
  const Eigen::Matrix3d r = rotEcefToEnu(lat, lon);
  return r.transpose() * cov_enu * r;
}

Eigen::Matrix3d enuCovariance(const SolutionEpoch& e) {
  const Geodetic g = ecefToGeodetic(e.pos);
  return covEcefToEnu(e.pos_cov, g.lat, g.lon);
}

}  // namespace canyon
