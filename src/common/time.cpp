#include "common/time.h"

#include <array>
#include <cmath>
#include <fmt/format.h>

namespace canyon {
namespace {

constexpr int64_t kGpsEpochDays = 3657;  // 1980-01-06 in days since 1970-01-01

// UTC dates at which GPST-UTC increased, with the new value (IERS Bulletin C).
struct Leap { int y, m, d, leap; };
constexpr std::array<Leap, 18> kLeaps{{
    {1981, 7, 1, 1},  {1982, 7, 1, 2},  {1983, 7, 1, 3},  {1985, 7, 1, 4},
    {1988, 1, 1, 5},  {1990, 1, 1, 6},  {1991, 1, 1, 7},  {1992, 7, 1, 8},
    {1993, 7, 1, 9},  {1994, 7, 1, 10}, {1996, 1, 1, 11}, {1997, 7, 1, 12},
    {1999, 1, 1, 13}, {2006, 1, 1, 14}, {2009, 1, 1, 15}, {2012, 7, 1, 16},
    {2015, 7, 1, 17}, {2017, 1, 1, 18},
}};

int64_t calendarToNs(const CalendarTime& c) {
  const int64_t days = daysFromCivil(c.year, c.month, c.day) - kGpsEpochDays;
  const int64_t whole = days * 86400 + c.hour * 3600 + c.minute * 60;
  const double fsec = std::floor(c.second);
  const auto frac_ns = static_cast<int64_t>(std::llround((c.second - fsec) * 1e9));
  return (whole + static_cast<int64_t>(fsec)) * kNsPerSec + frac_ns;
}

CalendarTime nsToCalendar(int64_t ns) {
  int64_t secs = ns / kNsPerSec;
  int64_t rem = ns % kNsPerSec;
  if (rem < 0) { rem += kNsPerSec; --secs; }
  int64_t days = secs / 86400;
  int64_t sod = secs % 86400;
  if (sod < 0) { sod += 86400; --days; }
  CalendarTime c;
  civilFromDays(days + kGpsEpochDays, c.year, c.month, c.day);
  c.hour = static_cast<int>(sod / 3600);
  c.minute = static_cast<int>((sod % 3600) / 60);
  c.second = static_cast<double>(sod % 60) + static_cast<double>(rem) * 1e-9;
  return c;
}

}  // namespace

int64_t daysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * static_cast<unsigned>(m + (m > 2 ? -3 : 9)) + 2) / 5 + static_cast<unsigned>(d) - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

void civilFromDays(int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(static_cast<int64_t>(yoe) + era * 400 + (m <= 2));
}

int leapSecondsAtUtc(const CalendarTime& utc) {
  const int64_t day = daysFromCivil(utc.year, utc.month, utc.day);
  int leap = 0;
  for (const auto& l : kLeaps)
    if (day >= daysFromCivil(l.y, l.m, l.d)) leap = l.leap;
  return leap;
}

int leapSecondsAtGps(GpsTime t) {
  int leap = 0;
  for (const auto& l : kLeaps) {
    const int64_t at = (daysFromCivil(l.y, l.m, l.d) - kGpsEpochDays) * 86400 + l.leap;
    if (t.ns >= at * kNsPerSec) leap = l.leap;
  }
  return leap;
}

GpsTime GpsTime::fromSeconds(double s) { return {static_cast<int64_t>(std::llround(s * 1e9))}; }

GpsTime GpsTime::fromWeekTow(int week, double tow_s) {
  return {static_cast<int64_t>(week) * kNsPerWeek + static_cast<int64_t>(std::llround(tow_s * 1e9))};
}

GpsTime GpsTime::fromCalendar(const CalendarTime& c) { return {calendarToNs(c)}; }

GpsTime GpsTime::fromUtc(const CalendarTime& c) {
  return {calendarToNs(c) + static_cast<int64_t>(leapSecondsAtUtc(c)) * kNsPerSec};
}

GpsTime GpsTime::fromBdt(int bdt_week, double sow) { return fromWeekTow(bdt_week + 1356, sow) + 14.0; }

GpsTime GpsTime::fromGst(int gst_week, double tow) { return fromWeekTow(gst_week + 1024, tow); }

// GLONASS time is UTC(SU) + 3 h. The leap-second count must be looked up at the UTC instant,
// not at the Moscow calendar date: between 00:00 and 03:00 Moscow time on the day of a leap
// second, UTC is still on the previous day.
GpsTime GpsTime::fromGlonass(const CalendarTime& c) {
  return fromUtc(nsToCalendar(calendarToNs(c) - 10800 * kNsPerSec));
}

int GpsTime::week() const {
  int64_t w = ns / kNsPerWeek;
  if (ns % kNsPerWeek < 0) --w;
  return static_cast<int>(w);
}

double GpsTime::tow() const {
  int64_t r = ns % kNsPerWeek;
  if (r < 0) r += kNsPerWeek;
  return static_cast<double>(r) * 1e-9;
}

CalendarTime GpsTime::calendar() const { return nsToCalendar(ns); }

CalendarTime GpsTime::utcCalendar() const {
  return nsToCalendar(ns - static_cast<int64_t>(leapSecondsAtGps(*this)) * kNsPerSec);
}

void GpsTime::bdt(int& w, double& sow) const {
  const GpsTime b = *this - 14.0;
  w = b.week() - 1356;
  sow = b.tow();
}

void GpsTime::gst(int& w, double& t) const {
  w = week() - 1024;
  t = tow();
}

CalendarTime GpsTime::glonassCalendar() const {
  return nsToCalendar(ns - static_cast<int64_t>(leapSecondsAtGps(*this)) * kNsPerSec + 10800 * kNsPerSec);
}

std::string GpsTime::toString(int decimals) const {
  // Round first so that 59.9996 s prints as the next minute, not "60.000".
  const double unit = std::pow(10.0, -decimals);
  const GpsTime r{static_cast<int64_t>(std::llround(std::round(seconds() / unit) * unit * 1e9))};
  const CalendarTime c = r.calendar();
  return fmt::format("{:04d}/{:02d}/{:02d} {:02d}:{:02d}:{:0{}.{}f}", c.year, c.month, c.day, c.hour,
                     c.minute, c.second, decimals > 0 ? decimals + 3 : 2, decimals);
}

GpsTime GpsTime::operator+(double dt_s) const {
  return {ns + static_cast<int64_t>(std::llround(dt_s * 1e9))};
}

double adjustWeekSeconds(double t, double ref) {
  double d = t - ref;
  if (d > 302400.0) t -= 604800.0;
  else if (d < -302400.0) t += 604800.0;
  return t;
}

}  // namespace canyon
