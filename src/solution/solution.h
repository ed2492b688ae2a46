#pragma once
// A navigation solution epoch, common to every mode (spp, rtk, rtk-ins, rtk-ins-vision), and the
// quality codes of RTKLIB's .pos format so that RTKLIB's tools read our output.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/time.h"

namespace canyon {

/// Solution quality, numbered as RTKLIB's Q column.
enum class Quality : int { None = 0, Fixed = 1, Float = 2, Sbas = 3, Dgnss = 4, Single = 5, Ppp = 6, DeadReckoning = 7 };

/// "fixed", "float", ... ("none" for an unknown value).
const char* qualityName(Quality q);

struct SolutionEpoch {
  GpsTime time;
  Quality quality = Quality::None;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();        ///< ECEF, m
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();    ///< ECEF, m^2
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();        ///< ECEF, m/s
  bool has_velocity = false;
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();  ///< attitude, body -> ENU
  bool has_attitude = false;
  int num_sats = 0;
  double age_s = 0.0;     ///< age of differential corrections, s
  double ratio = 0.0;     ///< ambiguity ratio test value
  int num_fixed = 0;      ///< fixed ambiguities
  double gdop = 0.0;
  double clock_drift_mps = 0.0;
};

/// Metadata written in file headers.
struct SolutionInfo {
  std::string program = "canyon";
  std::string mode;                 ///< spp, rtk, ...
  std::vector<std::string> inputs;  ///< input file names
  double elevation_mask_deg = 0.0;
  std::string systems;              ///< e.g. "G,R,E,C,J"
};

/// Covariance of a position rotated between ECEF and the local ENU frame at geodetic (lat, lon)
/// in radians: C_enu = R C_ecef R^T with R = rotEcefToEnu(lat, lon).
Eigen::Matrix3d covEcefToEnu(const Eigen::Matrix3d& cov_ecef, double lat, double lon);
Eigen::Matrix3d covEnuToEcef(const Eigen::Matrix3d& cov_enu, double lat, double lon);

/// The epoch's position covariance in the ENU frame at its own position, m^2.
Eigen::Matrix3d enuCovariance(const SolutionEpoch& e);

}  // namespace canyon
