#pragma once
// Nominal constellations as broadcast ephemerides, for scenarios without a navigation file.
//
// Each satellite flies one fixed orbit (Kepler elements in an inertial frame that coincides
// with ECEF at the start of the GPS week of the scenario start, plus a constant node rate);
// the records at successive toe describe that same orbit, so positions and clocks are
// continuous where the ephemeris selection switches from one record to the next:
//   M0 = M_ref + n (toe - T_ref)
//   Omega0 = Omega_ref + Omegadot (toe - T_ref) - we (toe - T_ref - toe_sow)
// (from Omega_k = Omega0 + (Omegadot - we) tk - we toe_sow, IS-GPS-200 Table 20-IV).
// BeiDou GEO (C01-C05) uses the inertial node and the -5 deg tilt of BDS-SIS-ICD 5.2.4.12: with
// i0 = 5 deg and the node at 180 deg in each record's own frame the orbit is equatorial.
// GLONASS records are state vectors every 30 min: the first from a circular orbit, each next
// one canyon's own RK4 propagation of the previous (gnss::glonassState), so records agree
// at the switch to far below a millimetre.
//
// Constellations (nominal, not a copy of any almanac):
//   GPS      30 satellites, 6 planes (55 deg), a = 26 560 km, 5 per plane with uneven spacing
//   Galileo  Walker 24/3/1, 56 deg, a = 29 600 km
//   BeiDou   MEO Walker 24/3/1 (55 deg, a = 27 906 km), 3 IGSO (55 deg) over 118 E and 2 over
//            95 E, 5 GEO at 58.75, 80, 110.5, 140, 160 E
//   GLONASS  24 satellites, 3 planes (64.8 deg), a = 25 510 km, channels shared by antipodes
//   QZSS     3 quasi-zenith (41 deg, e = 0.075) over 135 E, 1 GEO at 127 E
// Clocks: af0 up to +-0.2 ms, af1 up to +-5e-12 from a fixed seed (not the run seed: the
// orbits are part of the world), TGD/BGD 0. Records: GPS and QZSS every 2 h (fit 4 h),
// Galileo and BeiDou every hour, GLONASS every 30 min at hh:15 and hh:45 UTC; they cover
// [start - 1 h, start + duration + 1 h]. Klobuchar coefficients: kDefaultKlobuchar.
#include <string>
#include <vector>

#include "common/time.h"
#include "gnss/ephemeris.h"

namespace canyon::sim {

/// A typical mid-activity GPS broadcast Klobuchar set (also used as the true ionosphere of
/// navigation files that carry none).
gnss::Klobuchar defaultKlobuchar();

/// Broadcast records of the nominal constellations of `systems` ("G", "R", "E", "C", "J")
/// covering the time span.
gnss::NavData nominalConstellations(const std::vector<std::string>& systems, GpsTime start, double duration_s);

}  // namespace canyon::sim
