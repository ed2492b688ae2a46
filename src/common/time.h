#pragma once
// GNSS time scales on one base: GPS time as int64 nanoseconds since 1980-01-06 00:00:00 GPST.
//
// Relations used (IS-GPS-200, Galileo OS SIS ICD, BDS-SIS-ICD, GLONASS ICD 5.1):
//   GST = GPST (Galileo week 0 starts 1999-08-22, i.e. GPS week 1024)
//   BDT = GPST - 14 s (BDT week 0 starts 2006-01-01, i.e. GPS week 1356)
//   UTC = GPST - leap_seconds(t)   (18 s since 2017-01-01)
//   GLONASST = UTC + 3 h
#include <cstdint>
#include <string>

namespace canyon {

inline constexpr int64_t kNsPerSec = 1'000'000'000;
inline constexpr int64_t kSecPerWeek = 604'800;
inline constexpr int64_t kNsPerWeek = kSecPerWeek * kNsPerSec;

/// A calendar date and time of day in some time scale (no scale attached).
struct CalendarTime {
  int year = 1980, month = 1, day = 6, hour = 0, minute = 0;
  double second = 0.0;
};

/// An instant in GPS time, nanoseconds since the GPS epoch.
struct GpsTime {
  int64_t ns = 0;

  static GpsTime fromSeconds(double s);
  static GpsTime fromWeekTow(int week, double tow_s);
  /// Calendar date read as GPST.
  static GpsTime fromCalendar(const CalendarTime& c);
  /// Calendar date read as UTC (leap seconds applied).
  static GpsTime fromUtc(const CalendarTime& c);
  /// BeiDou week/second of week (BDT).
  static GpsTime fromBdt(int bdt_week, double sow);
  /// Galileo system time week/second of week.
  static GpsTime fromGst(int gst_week, double tow);
  /// GLONASS calendar time (UTC(SU) + 3 h).
  static GpsTime fromGlonass(const CalendarTime& c);

  double seconds() const { return static_cast<double>(ns) * 1e-9; }
  int week() const;
  double tow() const;  ///< seconds of GPS week, [0, 604800)
  CalendarTime calendar() const;     ///< as GPST
  CalendarTime utcCalendar() const;  ///< as UTC
  void bdt(int& week, double& sow) const;
  void gst(int& week, double& tow) const;
  CalendarTime glonassCalendar() const;

  /// "2024/06/24 08:20:00.000" in GPST.
  std::string toString(int decimals = 3) const;

  GpsTime operator+(double dt_s) const;
  GpsTime operator-(double dt_s) const { return *this + (-dt_s); }
  double operator-(const GpsTime& o) const { return static_cast<double>(ns - o.ns) * 1e-9; }
  auto operator<=>(const GpsTime&) const = default;
};

/// GPST - UTC in seconds at a GPS instant (from the built-in leap-second table).
int leapSecondsAtGps(GpsTime t);
/// GPST - UTC in seconds for a UTC calendar instant.
int leapSecondsAtUtc(const CalendarTime& utc);

/// Days since 1970-01-01 for a proleptic Gregorian date (no validation).
int64_t daysFromCivil(int y, int m, int d);
/// Inverse of daysFromCivil.
void civilFromDays(int64_t z, int& y, int& m, int& d);

/// Adjust a week-relative time t (s of week) to lie within half a week of a reference.
double adjustWeekSeconds(double t, double ref);

}  // namespace canyon
