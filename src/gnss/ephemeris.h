#pragma once
// Broadcast navigation messages as read from RINEX 2/3 navigation files.
#include <array>
#include <cstddef>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "common/time.h"
#include "gnss/satellite_id.h"

namespace canyon::gnss {

/// Keplerian broadcast ephemeris (GPS LNAV, Galileo I/NAV or F/NAV, BeiDou D1/D2, QZSS LNAV).
/// Times toe/toc are stored as GpsTime (converted from BDT/GST on reading).
struct KeplerEphemeris {
  SatId sat;
  GpsTime toc, toe, ttr;  ///< clock reference, ephemeris reference, transmission time
  int week = 0;           ///< week of toe in the system's own week count, as broadcast
  double toe_s = 0.0;     ///< toe in seconds of the system's week (BDT for BeiDou)
  double af0 = 0, af1 = 0, af2 = 0;  ///< clock polynomial, s, s/s, s/s^2
  double sqrt_a = 0, e = 0, i0 = 0, omega0 = 0, omega = 0, m0 = 0;
  double delta_n = 0, idot = 0, omega_dot = 0;
  double cuc = 0, cus = 0, crc = 0, crs = 0, cic = 0, cis = 0;
  std::array<double, 2> tgd{0, 0};  ///< GPS/QZS: TGD; GAL: BGD E5a/E1, E5b/E1; BDS: TGD1, TGD2
  int iode = 0, iodc = 0;
  int health = 0;
  double accuracy_m = 0;  ///< URA / SISA, m
  int code = 0;           ///< GPS codes on L2; Galileo data sources (bit 0 I/NAV E1-B, bit 1 F/NAV, bit 2 I/NAV E5b)
  double fit_interval_h = 0;  ///< GPS: hours as in RINEX (0 = unknown/4 h); QZSS: 2 (flag 0) or 4 (flag 1)
  int l2p_flag = 0;           ///< GPS L2 P data flag (RINEX BROADCAST ORBIT-5, field 4)
};

/// GLONASS broadcast ephemeris: state vector in PZ-90 at toe, with lunisolar acceleration.
struct GlonassEphemeris {
  SatId sat;
  GpsTime toe;        ///< reference time (converted from UTC(SU))
  GpsTime tof;        ///< message frame time
  int freq_channel = 0;  ///< k, -7..6
  int health = 0;
  int age_days = 0;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();  ///< m/s^2
  double tau_n = 0;    ///< clock bias, s (t_sys = t_sv + tau_n - gamma_n (t - toe))
  double gamma_n = 0;  ///< relative frequency bias
};

/// Klobuchar coefficients (alpha0..3, beta0..3). Units as broadcast (s, s/semicircle^k).
struct Klobuchar {
  std::array<double, 4> alpha{0, 0, 0, 0};
  std::array<double, 4> beta{0, 0, 0, 0};
  bool valid = false;
};

/// Everything read from one or more navigation files.
struct NavData {
  std::vector<KeplerEphemeris> kepler;
  std::vector<GlonassEphemeris> glonass;
  Klobuchar gps_iono;  ///< GPSA/GPSB (or RINEX 2 ION ALPHA/BETA)
  Klobuchar bds_iono;  ///< BDSA/BDSB
  std::array<double, 3> gal_iono{0, 0, 0};  ///< GAL ai0..ai2 (NeQuick)
  int leap_seconds = 0;  ///< GPST - UTC from the header (BDS-referenced values converted), 0 if absent
  std::size_t skipped_records = 0;  ///< SBAS/IRNSS records read but not kept (no model for them)

  /// Appends another file's records (duplicates are removed by sortAndDedup()).
  void merge(const NavData& other);
  /// Sorts by satellite and toe, and drops exact duplicate records.
  void sortAndDedup();
};

}  // namespace canyon::gnss
