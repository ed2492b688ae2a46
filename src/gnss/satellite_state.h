#pragma once
// Satellite position, velocity and clock from broadcast ephemerides.
//  - GPS, QZSS, Galileo, BeiDou MEO/IGSO: IS-GPS-200 20.3.3.4.3 Keplerian model;
//    BeiDou GEO with the extra -5 deg rotation of BDS-SIS-ICD 5.2.4.12.
//  - GLONASS: 4th-order Runge-Kutta integration of the PZ-90 equations of motion (ICD A.3.1.2).
//  - Clock: polynomial plus relativistic correction -2 sqrt(mu A) e sin(E) / c^2 for Kepler;
//    tau_n, gamma_n for GLONASS. Group delay (TGD/BGD) is applied by the caller per signal.
#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "gnss/ephemeris.h"

namespace canyon::gnss {

struct SatState {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< ECEF at transmission time, m
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< ECEF, m/s
  double clock_s = 0.0;        ///< satellite clock bias incl. relativity, s
  double clock_drift = 0.0;    ///< s/s
  double variance_m2 = 0.0;    ///< ephemeris + clock error variance, m^2
  int health = 0;
  int freq_channel = 0;        ///< GLONASS k
  std::array<double, 2> tgd{0, 0};
};

/// Which Galileo message is used when both are broadcast. I/NAV (E1-B/E5b) clocks refer to the
/// E1/E5b pair, F/NAV (E5a) clocks to E1/E5a; switching between them from one epoch to the next
/// steps the clock by the BGD difference, so one kind is preferred throughout and the other is
/// used only when no record of the preferred kind is within the validity window.
enum class GalileoNav : uint8_t { PreferInav, PreferFnav };

/// Chooses the ephemeris for `sat` valid at t (nearest toe within the system's validity window,
/// healthy only unless allow_unhealthy). nullptr if none. Windows |t - toe|: GPS/QZSS
/// max(2 h, fit interval / 2), Galileo 4 h, BeiDou 1 h, GLONASS 30 min. On equal distance the
/// record with toe <= t wins. See ephemeris_selection.cpp for the health rules.
const KeplerEphemeris* selectKepler(const NavData& nav, SatId sat, GpsTime t, bool allow_unhealthy = false,
                                    GalileoNav gal = GalileoNav::PreferInav);
const GlonassEphemeris* selectGlonass(const NavData& nav, SatId sat, GpsTime t, bool allow_unhealthy = false);

/// Kepler orbit at t (GPST); velocity and clock drift are the analytic time derivatives.
/// variance_m2 = URA/SISA^2 (500 m when the record gives none).
SatState keplerState(const KeplerEphemeris& eph, GpsTime t);
/// RK4 from toe to t in steps of at most 60 s; clock -tau_n + gamma_n (t - toe);
/// variance_m2 = (5 m)^2 (RINEX 3.04 carries no accuracy for GLONASS).
SatState glonassState(const GlonassEphemeris& eph, GpsTime t);

/// Satellite state at transmission time t_tx (GPST), from the best ephemeris; nullopt if none.
/// SBAS and IRNSS: always nullopt (no model).
std::optional<SatState> satelliteState(const NavData& nav, SatId sat, GpsTime t_tx,
                                       bool allow_unhealthy = false,
                                       GalileoNav gal = GalileoNav::PreferInav);

/// GLONASS frequency channel of a slot from the navigation data (or nullopt).
std::optional<int> glonassChannel(const NavData& nav, int slot);

}  // namespace canyon::gnss
