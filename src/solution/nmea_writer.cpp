// NMEA 0183 GGA and RMC output. Talker "GP" as RTKLIB writes it, which every NMEA reader accepts;
// positions carry 7 decimals of arc minutes (about 0.2 mm) so that the format costs no accuracy.
#include <cmath>
#include <cstdint>
#include <ostream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/writer_impl.h"

namespace canyon {
namespace {

constexpr double kMpsPerKnot = 1852.0 / 3600.0;
constexpr double kMinCourseSpeed = 0.1;  // m/s; below this the course is noise and left empty

// "ddmm.mmmmmmm": rounding is done once, in units of 1e-7 minute, so that 59.99999999' carries
// into the degrees instead of printing as "60.0000000".
std::string nmeaAngle(double deg_abs, int deg_digits) {
  constexpr int64_t kUnitsPerMin = 10'000'000;
  const auto units = static_cast<int64_t>(std::llround(deg_abs * 60.0 * static_cast<double>(kUnitsPerMin)));
  const int64_t d = units / (60 * kUnitsPerMin), rem = units % (60 * kUnitsPerMin);
  return fmt::format("{:0{}d}{:02d}.{:07d}", d, deg_digits, rem / kUnitsPerMin, rem % kUnitsPerMin);
}

struct NmeaTime {
  std::string hms, dmy;  // "hhmmss.ss", "ddmmyy" (UTC)
};

NmeaTime nmeaTime(GpsTime t) {
  constexpr int64_t kTick = 10'000'000;  // 10 ms in ns: the resolution of hhmmss.ss
  const int64_t q = t.ns >= 0 ? (t.ns + kTick / 2) / kTick : (t.ns - kTick / 2) / kTick;
  const CalendarTime c = GpsTime{q * kTick}.utcCalendar();
  const auto cs = static_cast<int>(std::llround(c.second * 100.0));
  return {fmt::format("{:02d}{:02d}{:02d}.{:02d}", c.hour, c.minute, cs / 100, cs % 100),
          fmt::format("{:02d}{:02d}{:02d}", c.day, c.month, c.year % 100)};
}

bool hasPosition(const SolutionEpoch& e) { return e.quality != Quality::None && e.pos.allFinite(); }

// RMC mode indicator (NMEA 0183 v4.10): A autonomous, D differential, E estimated, F float RTK,
// P precise, R RTK fixed, N not valid.
char rmcMode(Quality q) {
  switch (q) {
    case Quality::Fixed: return 'R';
    case Quality::Float: return 'F';
    case Quality::Dgnss:
    case Quality::Sbas: return 'D';
    case Quality::Ppp: return 'P';
    case Quality::DeadReckoning: return 'E';
    case Quality::Single: return 'A';
    case Quality::None: break;
  }
  return 'N';
}

bool isDifferential(Quality q) {
  return q == Quality::Fixed || q == Quality::Float || q == Quality::Dgnss || q == Quality::Sbas;
}

}  // namespace

std::string nmeaSentence(const std::string& body) {
  unsigned sum = 0;
  for (const unsigned char c : body) sum ^= c;
  return fmt::format("${}*{:02X}", body, sum & 0xFFu);
}

int ggaFixQuality(Quality q) {
  switch (q) {
    case Quality::Fixed: return 4;
    case Quality::Float: return 5;
    case Quality::Single: return 1;
    case Quality::Dgnss:
    case Quality::Sbas: return 2;
    case Quality::Ppp: return 3;
    case Quality::DeadReckoning: return 6;
    case Quality::None: break;
  }
  return 0;
}

std::string nmeaGga(const SolutionEpoch& e) {
  const NmeaTime t = nmeaTime(e.time);
  if (!hasPosition(e)) return nmeaSentence(fmt::format("GPGGA,{},,,,,0,00,,,M,,M,,", t.hms));
  const Geodetic g = ecefToGeodetic(e.pos);
  const std::string hdop = e.gdop > 0.0 && std::isfinite(e.gdop) ? fmt::format("{:.1f}", e.gdop) : "";
  const std::string age = isDifferential(e.quality) && e.age_s > 0.0 ? fmt::format("{:.1f}", e.age_s) : "";
  return nmeaSentence(fmt::format("GPGGA,{},{},{},{},{},{},{:02d},{},{:.4f},M,0.000,M,{},", t.hms,
                                  nmeaAngle(std::abs(g.lat) / kDeg, 2), g.lat >= 0.0 ? 'N' : 'S',
                                  nmeaAngle(std::abs(g.lon) / kDeg, 3), g.lon >= 0.0 ? 'E' : 'W',
                                  ggaFixQuality(e.quality), std::max(e.num_sats, 0), hdop, g.h, age));
}

std::string nmeaRmc(const SolutionEpoch& e) {
  const NmeaTime t = nmeaTime(e.time);
  if (!hasPosition(e)) return nmeaSentence(fmt::format("GPRMC,{},V,,,,,,,{},,,N", t.hms, t.dmy));
  const Geodetic g = ecefToGeodetic(e.pos);
  std::string speed, course;
  if (e.has_velocity && e.vel.allFinite()) {
    const Eigen::Vector3d v = rotEcefToEnu(g.lat, g.lon) * e.vel;
    const double s = std::hypot(v.x(), v.y());
    speed = fmt::format("{:.3f}", s / kMpsPerKnot);
    if (s >= kMinCourseSpeed) {
      double c = std::atan2(v.x(), v.y()) / kDeg;
      if (c < 0.0) c += 360.0;
      course = fmt::format("{:.2f}", c);
    }
  }
  return nmeaSentence(fmt::format("GPRMC,{},A,{},{},{},{},{},{},{},,,{}", t.hms,
                                  nmeaAngle(std::abs(g.lat) / kDeg, 2), g.lat >= 0.0 ? 'N' : 'S',
                                  nmeaAngle(std::abs(g.lon) / kDeg, 3), g.lon >= 0.0 ? 'E' : 'W', speed, course,
                                  t.dmy, rmcMode(e.quality)));
}

namespace detail {
namespace {

class NmeaWriter : public SolutionWriter {
 public:
  explicit NmeaWriter(std::ostream& out) : out_(out) {}
  // RMC first, as RTKLIB writes it: GGA has no date, so readers date it from the preceding RMC.
  void write(const SolutionEpoch& e) override { out_ << nmeaRmc(e) << "\r\n" << nmeaGga(e) << "\r\n"; }
  void finish() override { out_.flush(); }

 private:
  std::ostream& out_;
};

}  // namespace

std::unique_ptr<SolutionWriter> makeNmeaWriter(std::ostream& out, const SolutionInfo&) {
  return std::make_unique<NmeaWriter>(out);
}

}  // namespace detail
}  // namespace canyon
