#pragma once
// WGS-84 geodesy: ECEF <-> geodetic, local East-North-Up frames, azimuth/elevation.
// Angles in radians unless a name says _deg. ECEF positions in metres.
#include <Eigen/Core>

namespace canyon {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;
inline constexpr double kSpeedOfLight = 299792458.0;      ///< m/s
inline constexpr double kWgs84A = 6378137.0;              ///< semi-major axis, m
inline constexpr double kWgs84F = 1.0 / 298.257223563;    ///< flattening
inline constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  ///< first eccentricity squared
inline constexpr double kOmegaEarth = 7.2921151467e-5;    ///< WGS-84 Earth rotation rate, rad/s

/// Geodetic coordinates: latitude, longitude (rad), ellipsoidal height (m).
struct Geodetic {
  double lat = 0.0, lon = 0.0, h = 0.0;
};

Eigen::Vector3d geodeticToEcef(const Geodetic& g);
/// Closed-form-initialised iteration; accurate to < 0.1 mm for |h| < 1e5 km. Origin maps to h = -a.
Geodetic ecefToGeodetic(const Eigen::Vector3d& p_e);

/// Rotation R_enu_ecef: rows are the E, N, U unit vectors at (lat, lon).
Eigen::Matrix3d rotEcefToEnu(double lat, double lon);
/// Vector from origin to p, expressed in the ENU frame at the origin.
Eigen::Vector3d ecefToEnu(const Eigen::Vector3d& p_e, const Eigen::Vector3d& origin_e);
Eigen::Vector3d enuToEcef(const Eigen::Vector3d& enu, const Eigen::Vector3d& origin_e);

/// Azimuth (from north, clockwise) and elevation of line of sight rx -> sat.
struct AzEl {
  double az = 0.0, el = 0.0;
};
AzEl azimuthElevation(const Eigen::Vector3d& rx_e, const Eigen::Vector3d& sat_e);

}  // namespace canyon
