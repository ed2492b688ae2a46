// RINEX 3.04 mixed navigation writer. Numbers are D19.12 fields (written with 'E', as most
// RINEX 3 writers do), so that read -> write -> read keeps every value to 13 significant digits.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "gnss/nav_records.h"
#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

/// One 19-column number. Magnitudes below 1e-99 print as 0 and above 1e99 are clamped, because
/// a three-digit exponent would widen the field and shift every later column.
std::string num(double x) {
  if (!std::isfinite(x) || std::fabs(x) < 1e-99) x = 0.0;
  if (std::fabs(x) > 9.999999999999e99) x = std::copysign(9.999999999999e99, x);
  return fmt::format("{:19.12E}", x);
}

std::string headerLine(const std::string& body, const char* label) {
  return fmt::format("{:<60.60}{:<20}\n", body, label);
}

std::string epochText(const CalendarTime& c) {
  return fmt::format("{:04d} {:02d} {:02d} {:02d} {:02d} {:02d}", c.year, c.month, c.day, c.hour,
                     c.minute, static_cast<int>(std::lround(c.second)));
}

/// A time printed as integer seconds: round first so that 59.6 s becomes the next minute.
CalendarTime wholeSecond(GpsTime t, double scale_offset_s) {
  const GpsTime s = t - scale_offset_s;
  int64_t sec = (s.ns + kNsPerSec / 2) / kNsPerSec;
  if ((s.ns + kNsPerSec / 2) % kNsPerSec < 0) --sec;  // floor for times before 1980
  return GpsTime{sec * kNsPerSec}.calendar();
}

void orbit(std::ostream& out, double a, double b, double c, double d) {
  out << "    " << num(a) << num(b) << num(c) << num(d) << '\n';
}

/// UTC date of the earliest toe (1980-01-06 without records), floored to the second.
CalendarTime dataDate(const NavData& nav) {
  GpsTime first{INT64_MAX};
  for (const auto& e : nav.kepler) first = std::min(first, e.toe);
  for (const auto& g : nav.glonass) first = std::min(first, g.toe);
  if (first.ns == INT64_MAX) first = GpsTime{};
  const GpsTime utc = first - static_cast<double>(leapSecondsAtGps(first));
  int64_t sec = utc.ns / kNsPerSec;
  if (utc.ns % kNsPerSec < 0) --sec;
  return GpsTime{sec * kNsPerSec}.calendar();
}

void writeHeader(std::ostream& out, const NavData& nav) {
  out << headerLine(fmt::format("{:9.2f}{:11}{:<20}{:<20}", 3.04, "", "N: GNSS NAV DATA", "M: MIXED"),
                    "RINEX VERSION / TYPE");
  // The date is derived from the data (the earliest record epoch, UTC), never the wall clock,
  // so that the same records give byte-identical files (the simulator relies on it).
  const CalendarTime d = dataDate(nav);
  out << headerLine(fmt::format("{:<20}{:<20}{:04d}{:02d}{:02d} {:02d}{:02d}{:02d} UTC", "canyon", "", d.year,
                                d.month, d.day, d.hour, d.minute, static_cast<int>(d.second)),
                    "PGM / RUN BY / DATE");
  auto iono = [&](const char* kind, const double* v, int n) {
    std::string body = fmt::format("{:<4} ", kind);
    for (int i = 0; i < n; ++i) body += fmt::format("{:12.4E}", v[i]);
    out << headerLine(body, "IONOSPHERIC CORR");
  };
  if (nav.gps_iono.valid) {
    iono("GPSA", nav.gps_iono.alpha.data(), 4);
    iono("GPSB", nav.gps_iono.beta.data(), 4);
  }
  if (nav.gal_iono[0] != 0.0 || nav.gal_iono[1] != 0.0 || nav.gal_iono[2] != 0.0)
    iono("GAL", nav.gal_iono.data(), 3);
  if (nav.bds_iono.valid) {
    iono("BDSA", nav.bds_iono.alpha.data(), 4);
    iono("BDSB", nav.bds_iono.beta.data(), 4);
  }
  if (nav.leap_seconds != 0) out << headerLine(fmt::format("{:6d}", nav.leap_seconds), "LEAP SECONDS");
  out << headerLine("", "END OF HEADER");
}

void writeKepler(std::ostream& out, const KeplerEphemeris& e) {
  const System sys = e.sat.sys;
  const bool bds = sys == System::BDS;
  // toe and ttr are written in the system's week (BDT for BeiDou), toc in the system's time.
  const int w = nav::systemWeek(sys, e.toe);
  const GpsTime week_start = nav::systemWeekStart(sys, w);
  const double toe_s = e.toe - week_start;
  const double ttr_s = e.ttr - week_start;
  const int week = e.week != 0 ? e.week : w;
  out << e.sat.toString() << ' ' << epochText(wholeSecond(e.toc, bds ? 14.0 : 0.0)) << num(e.af0)
      << num(e.af1) << num(e.af2) << '\n';
  orbit(out, e.iode, e.crs, e.delta_n, e.m0);
  orbit(out, e.cuc, e.e, e.cus, e.sqrt_a);
  orbit(out, toe_s, e.cic, e.omega0, e.cis);
  orbit(out, e.i0, e.crc, e.omega, e.omega_dot);
  const bool gps_like = sys == System::GPS || sys == System::QZS;
  orbit(out, e.idot, e.code, week, gps_like ? e.l2p_flag : 0);
  orbit(out, e.accuracy_m, e.health, e.tgd[0], gps_like ? e.iodc : e.tgd[1]);
  double last = 0.0;  // GPS fit interval (h), QZSS fit flag, BeiDou AODC, Galileo spare
  if (sys == System::GPS) last = e.fit_interval_h;
  else if (sys == System::QZS) last = e.fit_interval_h > 2.0 ? 1.0 : 0.0;
  else if (bds) last = e.iodc;
  out << "    " << num(ttr_s) << num(last) << '\n';
}

void writeGlonass(std::ostream& out, const GlonassEphemeris& g) {
  // Epoch in UTC; message frame time in seconds of the UTC week (see decodeGlonass).
  const double leap = leapSecondsAtGps(g.toe);
  const double tof_utc_s = (g.tof - leap).tow();
  out << g.sat.toString() << ' ' << epochText(wholeSecond(g.toe, leap)) << num(-g.tau_n)
      << num(g.gamma_n) << num(tof_utc_s) << '\n';
  const Eigen::Vector3d p = g.pos * 1e-3, v = g.vel * 1e-3, a = g.acc * 1e-3;
  orbit(out, p.x(), v.x(), a.x(), g.health);
  orbit(out, p.y(), v.y(), a.y(), g.freq_channel);
  orbit(out, p.z(), v.z(), a.z(), g.age_days);
}

}  // namespace

void writeRinexNav(std::ostream& out, const NavData& nav) {
  writeHeader(out, nav);
  for (const auto& e : nav.kepler)
    if (e.sat.sys == System::GPS || e.sat.sys == System::GAL || e.sat.sys == System::BDS ||
        e.sat.sys == System::QZS)
      writeKepler(out, e);
  for (const auto& g : nav.glonass) writeGlonass(out, g);
}

void writeRinexNav(const std::string& path, const NavData& nav) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  writeRinexNav(out, nav);
  out.flush();
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace canyon::gnss
