#include "sim/gnss_constellation.h"

#include <algorithm>
#include <cmath>

#include "common/geodesy.h"
#include "gnss/nav_records.h"
#include "gnss/satellite_state.h"
#include "sim/random.h"

namespace canyon::sim {
namespace {

using gnss::GlonassEphemeris;
using gnss::KeplerEphemeris;
using gnss::SatId;
using gnss::System;

// Same constants as canyon's orbit code (kepler_orbit.cpp): the elements are built for them.
constexpr double kMuGps = 3.986005e14, kMuGal = 3.986004418e14;
constexpr double kWeGps = 7.2921151467e-5, kWeBds = 7.292115e-5;
constexpr uint64_t kClockSeed = 0xC10C5EEDull;  // fixed: the satellite clocks are part of the world

struct Orbit {
  SatId sat;
  double a = 0, e = 0, inc = 0, omega = 0;  ///< m, -, rad, rad (argument of perigee)
  double node_ref = 0, m_ref = 0;            ///< rad at T_ref (inertial = ECEF at T_ref)
  double node_rate = 0;                      ///< rad/s, inertial node precession
  bool bds_geo = false;                      ///< m_ref is then the longitude - pi
};

double wrapPi(double x) { return std::remainder(x, 2.0 * kPi); }

double muOf(System s) { return s == System::GAL || s == System::BDS ? kMuGal : kMuGps; }
double weOf(System s) { return s == System::BDS ? kWeBds : kWeGps; }
double geosyncRadius(System s) { return std::cbrt(muOf(s) / (weOf(s) * weOf(s))); }

SatId sat(System s, int prn) { return SatId{s, static_cast<uint8_t>(prn)}; }

/// Walker constellation t/p/f: `planes` planes of `per_plane` satellites, PRNs from `prn0`.
void walker(std::vector<Orbit>& out, System s, int prn0, int planes, int per_plane, int f, double a,
            double inc_deg, double node_rate) {
  const int total = planes * per_plane;
  for (int p = 0; p < planes; ++p)
    for (int j = 0; j < per_plane; ++j) {
      Orbit o;
      o.sat = sat(s, prn0 + p * per_plane + j);
      o.a = a;
      o.e = 2e-4;
      o.inc = inc_deg * kDeg;
      o.node_ref = 2.0 * kPi * p / planes;
      o.m_ref = 2.0 * kPi * j / per_plane + 2.0 * kPi * f * p / total;
      o.node_rate = node_rate;
      out.push_back(o);
    }
}

/// Geosynchronous inclined orbits sharing one ground track crossing the equator at lon0.
void igso(std::vector<Orbit>& out, System s, std::initializer_list<int> prns, double lon0_deg, double inc_deg,
          double e, double omega_deg, double node0_deg) {
  int k = 0;
  for (int prn : prns) {
    Orbit o;
    o.sat = sat(s, prn);
    o.a = geosyncRadius(s);
    o.e = e;
    o.inc = inc_deg * kDeg;
    o.omega = omega_deg * kDeg;
    o.node_ref = (node0_deg + 120.0 * k) * kDeg;
    o.m_ref = wrapPi(lon0_deg * kDeg - o.node_ref - o.omega);
    out.push_back(o);
    ++k;
  }
}

std::vector<Orbit> keplerOrbits(const std::vector<std::string>& systems) {
  auto has = [&](const char* c) { return std::find(systems.begin(), systems.end(), c) != systems.end(); };
  std::vector<Orbit> out;
  if (has("G")) {
    // 6 planes A-F of 5, uneven in-plane spacing as in the real constellation.
    const double slots[5] = {0.0, 78.0, 151.0, 222.0, 290.0};
    for (int p = 0; p < 6; ++p)
      for (int j = 0; j < 5; ++j) {
        Orbit o;
        o.sat = sat(System::GPS, 1 + p * 5 + j);
        o.a = 26'559'700.0;
        o.e = 0.002 + 0.002 * ((p + 2 * j) % 5);
        o.inc = 55.0 * kDeg;
        o.omega = (37.0 * (p * 5 + j)) * kDeg;
        o.node_ref = p * 60.0 * kDeg;
        o.m_ref = wrapPi((slots[j] + 15.0 * p) * kDeg - o.omega);
        o.node_rate = -8.0e-9;
        out.push_back(o);
      }
  }
  if (has("E")) walker(out, System::GAL, 1, 3, 8, 1, 29'600'000.0, 56.0, -5.5e-9);
  if (has("C")) {
    walker(out, System::BDS, 19, 3, 8, 1, 27'906'000.0, 55.0, -7.0e-9);
    igso(out, System::BDS, {6, 7, 8}, 118.0, 55.0, 0.0, 0.0, 0.0);
    igso(out, System::BDS, {9, 10}, 95.0, 55.0, 0.0, 0.0, 60.0);
    const double geo_lon[5] = {140.0, 80.0, 110.5, 160.0, 58.75};
    for (int k = 0; k < 5; ++k) {
      Orbit o;
      o.sat = sat(System::BDS, 1 + k);
      o.a = geosyncRadius(System::BDS);
      o.bds_geo = true;
      o.m_ref = wrapPi(geo_lon[k] * kDeg - kPi);
      out.push_back(o);
    }
  }
  if (has("J")) {
    igso(out, System::QZS, {1, 2, 3}, 135.0, 41.0, 0.075, 270.0, 0.0);
    Orbit o;
    o.sat = sat(System::QZS, 7);
    o.a = geosyncRadius(System::QZS);
    o.inc = 0.05 * kDeg;
    o.m_ref = 127.0 * kDeg;
    out.push_back(o);
  }
  return out;
}

KeplerEphemeris keplerRecord(const Orbit& o, GpsTime toe, GpsTime t_ref, int iod, double af0, double af1) {
  const System s = o.sat.sys;
  const double mu = muOf(s), we = weOf(s);
  const double n = std::sqrt(mu / (o.a * o.a * o.a));
  const double dt = toe - t_ref;
  const double toe_sow = toe - gnss::nav::systemWeekStart(s, gnss::nav::systemWeek(s, toe));
  KeplerEphemeris e;
  e.sat = o.sat;
  e.toe = e.toc = toe;
  e.ttr = toe - 900.0;
  e.toe_s = toe_sow;
  e.sqrt_a = std::sqrt(o.a);
  e.e = o.e;
  e.omega = o.omega;
  if (o.bds_geo) {
    // Node at 180 deg in the record's frame and i0 = 5 deg: the -5 deg tilt makes it equatorial;
    // n = we keeps the longitude (pi + u) fixed at m_ref + pi.
    e.i0 = 5.0 * kDeg;
    e.omega0 = wrapPi(kPi + we * toe_sow);
    e.m0 = o.m_ref;
  } else {
    e.i0 = o.inc;
    e.omega0 = wrapPi(o.node_ref + o.node_rate * dt - we * (dt - toe_sow));
    e.m0 = wrapPi(o.m_ref + n * dt);
    e.omega_dot = o.node_rate;
  }
  e.af0 = af0 + af1 * dt;
  e.af1 = af1;
  e.iode = e.iodc = iod;
  switch (s) {
    case System::GPS: e.accuracy_m = 2.0; e.code = 1; e.fit_interval_h = 4.0; break;
    case System::QZS: e.accuracy_m = 2.8; e.code = 1; e.fit_interval_h = 2.0; break;
    case System::GAL: e.accuracy_m = 3.12; e.code = 517; break;  // I/NAV E1-B + E5b, E5b/E1 clocks
    default: e.accuracy_m = 2.0; break;
  }
  return e;
}

/// toe grid of a system: every `step_s`, offset `offset_s` (GPST), covering [t0, t1].
std::vector<GpsTime> toeGrid(GpsTime t0, GpsTime t1, int64_t step_s, int64_t offset_s) {
  const int64_t step = step_s * kNsPerSec, off = offset_s * kNsPerSec;
  int64_t k = (t0.ns - off) / step;
  if (k * step + off > t0.ns) --k;
  std::vector<GpsTime> out;
  for (; k * step + off <= t1.ns + step; ++k) out.push_back(GpsTime{k * step + off});
  return out;
}

void glonassRecords(gnss::NavData& nav, GpsTime t0, GpsTime t1, GpsTime t_ref) {
  // Channels: antipodal slots (4 apart in a plane) share one.
  const int channels[3][4] = {{1, -4, 5, 6}, {-2, -7, 0, -1}, {4, -3, 3, 2}};
  constexpr double a = 25'510'000.0, mu = 3.9860044e14, we = 7.292115e-5;
  const double n = std::sqrt(mu / (a * a * a)), inc = 64.8 * kDeg;
  const int leap = leapSecondsAtGps(t0);
  const std::vector<GpsTime> toes = toeGrid(t0, t1, 1800, 900 + leap);  // hh:15, hh:45 UTC
  for (int slot = 1; slot <= 24; ++slot) {
    const int p = (slot - 1) / 8, j = (slot - 1) % 8;
    Rng rng(deriveSeed(kClockSeed, "glonass", static_cast<uint64_t>(slot)));
    GlonassEphemeris g;
    g.sat = sat(System::GLO, slot);
    g.freq_channel = channels[p][j % 4];
    g.tau_n = rng.uniform(-1e-4, 1e-4);
    g.gamma_n = rng.uniform(-2e-12, 2e-12);
    // First state vector from the circular inertial orbit, rotated into ECEF.
    const double node = p * 120.0 * kDeg;
    const double dt = toes.front() - t_ref;
    const double u = 2.0 * kPi * j / 8 + p * 15.0 * kDeg + n * dt;
    const Eigen::Vector3d r_i(a * (std::cos(u) * std::cos(node) - std::sin(u) * std::cos(inc) * std::sin(node)),
                              a * (std::cos(u) * std::sin(node) + std::sin(u) * std::cos(inc) * std::cos(node)),
                              a * std::sin(u) * std::sin(inc));
    const Eigen::Vector3d v_i(a * n * (-std::sin(u) * std::cos(node) - std::cos(u) * std::cos(inc) * std::sin(node)),
                              a * n * (-std::sin(u) * std::sin(node) + std::cos(u) * std::cos(inc) * std::cos(node)),
                              a * n * std::cos(u) * std::sin(inc));
    const double th = we * dt, c = std::cos(th), s = std::sin(th);
    g.pos = {c * r_i.x() + s * r_i.y(), -s * r_i.x() + c * r_i.y(), r_i.z()};
    const Eigen::Vector3d v_rot(c * v_i.x() + s * v_i.y(), -s * v_i.x() + c * v_i.y(), v_i.z());
    g.vel = v_rot + we * Eigen::Vector3d(g.pos.y(), -g.pos.x(), 0.0);
    for (std::size_t k = 0; k < toes.size(); ++k) {
      if (k > 0) {
        // Continue the previous record's own propagation: records agree at every switch.
        const gnss::SatState st = gnss::glonassState(g, toes[k]);
        g.pos = st.pos;
        g.vel = st.vel;
        g.tau_n -= g.gamma_n * (toes[k] - g.toe);
      }
      g.toe = toes[k];
      g.tof = toes[k] - 900.0;
      nav.glonass.push_back(g);
    }
  }
}

}  // namespace

gnss::Klobuchar defaultKlobuchar() {
  gnss::Klobuchar k;
  k.alpha = {1.1176e-08, 7.4506e-09, -5.9605e-08, -5.9605e-08};
  k.beta = {9.0112e+04, 0.0, -1.9661e+05, -6.5536e+04};
  k.valid = true;
  return k;
}

gnss::NavData nominalConstellations(const std::vector<std::string>& systems, GpsTime start, double duration_s) {
  gnss::NavData nav;
  nav.gps_iono = defaultKlobuchar();
  nav.leap_seconds = leapSecondsAtGps(start);
  const GpsTime t0 = start - 3600.0, t1 = start + (duration_s + 3600.0);
  const GpsTime t_ref = GpsTime::fromWeekTow(start.week(), 0.0);
  int index = 0;
  for (const Orbit& o : keplerOrbits(systems)) {
    Rng rng(deriveSeed(kClockSeed, "kepler", static_cast<uint64_t>(index++)));
    const double af0 = rng.uniform(-2e-4, 2e-4), af1 = rng.uniform(-5e-12, 5e-12);
    const System s = o.sat.sys;
    // GPS/QZSS every 2 h; Galileo hourly; BeiDou hourly on whole BDT hours (GPST - 14 s).
    const int64_t step = s == System::GPS || s == System::QZS ? 7200 : 3600;
    const int64_t offset = s == System::BDS ? 14 : 0;
    int iod = 0;
    for (GpsTime toe : toeGrid(t0, t1, step, offset)) {
      nav.kepler.push_back(keplerRecord(o, toe, t_ref, iod, af0, af1));
      iod = (iod + 1) % 256;
    }
  }
  if (std::find(systems.begin(), systems.end(), "R") != systems.end()) glonassRecords(nav, t0, t1, t_ref);
  return nav;
}

}  // namespace canyon::sim
