#include "gnss/nav_records.h"

#include <cmath>

#include "gnss/nav_fields.h"

namespace canyon::gnss::nav {
namespace {

constexpr double kHalfWeek = 302400.0;

/// The instant with seconds-of-week `sow` (system weeks) nearest to `ref`. Broadcast week
/// numbers are unreliable (GPS 10-bit roll-overs in old RINEX 2 files, Galileo weeks written
/// as GST or as GPS weeks), so the week is taken from the record's epoch instead.
int nearestWeek(System sys, double sow, GpsTime ref) {
  int w = systemWeek(sys, ref);
  const double d = (systemWeekStart(sys, w) + sow) - ref;
  if (d > kHalfWeek) --w;
  else if (d < -kHalfWeek) ++w;
  return w;
}

bool inRange(double x, double lo, double hi) { return x >= lo && x <= hi; }

}  // namespace

int orbitLines(System sys, double version) {
  switch (sys) {
    case System::GLO: return version >= 3.05 - 1e-9 ? 4 : 3;  // 3.05 added a fourth line
    case System::SBS: return 3;
    default: return 7;
  }
}

GpsTime systemWeekStart(System sys, int w) {
  return sys == System::BDS ? GpsTime::fromBdt(w, 0.0) : GpsTime::fromWeekTow(w, 0.0);
}

int systemWeek(System sys, GpsTime t) {
  if (sys != System::BDS) return t.week();
  int w = 0;
  double sow = 0.0;
  t.bdt(w, sow);
  return w;
}

std::string decodeKepler(const RawRecord& r, KeplerEphemeris& e) {
  const auto& v = r.v;
  e = KeplerEphemeris{};
  e.sat = r.sat;
  const System sys = r.sat.sys;
  // Epochs are printed in the system's time: GPST, GST (= GPST), QZSST (= GPST), BDT.
  e.toc = GpsTime::fromCalendar(r.epoch) + (sys == System::BDS ? 14.0 : 0.0);
  e.af0 = v[0];
  e.af1 = v[1];
  e.af2 = v[2];
  e.crs = v[4];
  e.delta_n = v[5];
  e.m0 = v[6];
  e.cuc = v[7];
  e.e = v[8];
  e.cus = v[9];
  e.sqrt_a = v[10];
  e.toe_s = v[11];
  e.cic = v[12];
  e.omega0 = v[13];
  e.cis = v[14];
  e.i0 = v[15];
  e.crc = v[16];
  e.omega = v[17];
  e.omega_dot = v[18];
  e.idot = v[19];
  e.accuracy_m = v[23];
  e.tgd = {v[25], 0.0};
  const bool gps_like = sys == System::GPS || sys == System::QZS;
  bool ok = realToInt(v[3], e.iode) && realToInt(v[20], e.code) && realToInt(v[21], e.week) &&
            realToInt(v[24], e.health);
  if (gps_like) {
    ok = ok && realToInt(v[22], e.l2p_flag) && realToInt(v[26], e.iodc);
    // RINEX 3: GPS fit interval in hours; QZSS a flag (0: 2 h, 1: more than 2 h).
    e.fit_interval_h = sys == System::QZS ? (v[28] != 0.0 ? 4.0 : 2.0) : v[28];
  } else {
    e.tgd[1] = v[26];
    if (sys == System::BDS) ok = ok && realToInt(v[28], e.iodc);  // AODC
  }
  if (!ok) return "integer field out of range";
  if (!inRange(e.sqrt_a, 1000.0, 10000.0)) return "implausible sqrt(A)";
  if (!inRange(e.e, 0.0, 0.9)) return "implausible eccentricity";
  if (!inRange(e.toe_s, 0.0, 604800.0)) return "toe outside the week";
  if (!inRange(e.week, 0, 99999)) return "implausible week number";
  if (!inRange(v[27], -4e9, 4e9) || !inRange(e.fit_interval_h, -1e6, 1e6)) return "implausible transmission time";
  for (double x : {e.i0, e.omega0, e.omega, e.m0})
    if (!inRange(x, -100.0, 100.0)) return "implausible angle";

  const int w = nearestWeek(sys, e.toe_s, e.toc);
  const GpsTime week_start = systemWeekStart(sys, w);
  e.toe = week_start + e.toe_s;
  // The transmission time refers to the same week as toe (RINEX: "adjust by +-604800 to refer
  // to the reported week"); 0.9999E9 (unknown) stays a far-future value.
  e.ttr = week_start + v[27];
  // Seconds of week, possibly +-604800 off, or 0.9999E9 when unknown. Checked relative to the
  // week that contains toe, which is what the writer prints, so that a kept record re-reads.
  const double ttr_rel = e.ttr - systemWeekStart(sys, systemWeek(sys, e.toe));
  if (!inRange(ttr_rel, -2e9, 2e9)) return "implausible transmission time";
  return {};
}

std::string decodeGlonass(const RawRecord& r, GlonassEphemeris& g) {
  const auto& v = r.v;
  g = GlonassEphemeris{};
  g.sat = r.sat;
  g.toe = GpsTime::fromUtc(r.epoch);  // RINEX GLONASS epochs are UTC
  g.tau_n = -v[0];                    // RINEX stores -TauN
  g.gamma_n = v[1];
  g.pos = Eigen::Vector3d(v[3], v[7], v[11]) * 1e3;
  g.vel = Eigen::Vector3d(v[4], v[8], v[12]) * 1e3;
  g.acc = Eigen::Vector3d(v[5], v[9], v[13]) * 1e3;
  if (!realToInt(v[6], g.health) || !realToInt(v[10], g.freq_channel) || !realToInt(v[14], g.age_days))
    return "integer field out of range";
  if (!inRange(g.freq_channel, -7, 13)) return "frequency number outside -7..13";
  if (!inRange(g.pos.norm(), 1e6, 1e8)) return "implausible satellite position";
  if (!(g.vel.norm() < 2e4) || !(g.acc.norm() < 1.0)) return "implausible velocity or acceleration";
  if (!inRange(v[2], -1e7, 1e7)) return "implausible message frame time";
  // Message frame time: seconds of the UTC week (RINEX 2.11 and 3.x).
  const int leap = leapSecondsAtGps(g.toe);
  const GpsTime toe_utc = g.toe - static_cast<double>(leap);
  int w = toe_utc.week();
  const double d = GpsTime::fromWeekTow(w, v[2]) - toe_utc;
  if (d > kHalfWeek) --w;
  else if (d < -kHalfWeek) ++w;
  g.tof = GpsTime::fromWeekTow(w, v[2]) + static_cast<double>(leap);
  return {};
}

}  // namespace canyon::gnss::nav
