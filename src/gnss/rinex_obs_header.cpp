// RINEX observation header: the version line and the header records that fix what the data
// records hold (observation types, phase shifts, GLONASS slots, scale factors, first epoch and
// its time system). Part of the ObsReader of rinex_obs_parser.h.
#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "gnss/rinex_obs_parser.h"

namespace canyon::gnss::obs {
namespace {

int daysInMonth(int y, int m) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : kDays[m - 1];
}

}  // namespace

bool isKnownHeaderLabel(std::string_view label) {
  static constexpr std::string_view kLabels[] = {
      "COMMENT", "MARKER NAME", "MARKER NUMBER", "MARKER TYPE", "OBSERVER / AGENCY",
      "REC # / TYPE / VERS", "ANT # / TYPE", "APPROX POSITION XYZ", "ANTENNA: DELTA H/E/N",
      "ANTENNA: DELTA X/Y/Z", "WAVELENGTH FACT L1/2", "# / TYPES OF OBSERV", "INTERVAL",
      "TIME OF FIRST OBS", "TIME OF LAST OBS", "RCV CLOCK OFFS APPL", "LEAP SECONDS",
      "# OF SATELLITES", "PRN / # OF OBS", "SYS / # / OBS TYPES", "SYS / PHASE SHIFT",
      "GLONASS SLOT / FRQ #", "GLONASS COD/PHS/BIS", "SIGNAL STRENGTH UNIT", "END OF HEADER"};
  return std::find(std::begin(kLabels), std::end(kLabels), label) != std::end(kLabels);
}

void ObsReader::fail(std::string reason) const {
  throw InputError(name_, lines_.lineNumber(), std::move(reason));
}

void ObsReader::headerWarn(std::string reason) { diag_.warn(name_, lines_.lineNumber(), std::move(reason)); }

void ObsReader::readHeader() {
  std::string_view line;
  if (!lines_.next(line)) throw InputError(name_, 0, "empty file, expected a RINEX observation header");
  readVersionLine(line);
  ObsHeader& h = data_.header;
  for (;;) {
    if (!lines_.next(line)) fail("file ends before END OF HEADER");
    if (lines_.lineNumber() > kMaxHeaderLines) fail("no END OF HEADER in the first 10000 lines");
    if (lines_.hasControlBytes()) fail("binary data in the header, expected RINEX text");
    if (lines_.clipped()) fail("header line longer than 4096 characters");
    const std::string_view label = headerLabel(line);
    if (label == "END OF HEADER") break;
    if ((!v2_ && !line.empty() && line[0] == '>') ||
        (v2_ && looksLikeV2Epoch(line) && !isKnownHeaderLabel(label)))
      fail("epoch record before END OF HEADER");
    headerRecord(line, label, h);
  }
  if (pending_types_ > 0)
    fail(fmt::format("observation types of system {} end early: {} more expected", pending_sys_,
                     pending_types_));
  if (v2_ ? v2_types_.empty() : h.obs_types.empty())
    fail(v2_ ? "END OF HEADER without '# / TYPES OF OBSERV'"
             : "END OF HEADER without 'SYS / # / OBS TYPES'");
  if (!v2_) buildV3Layouts();
  if (!has_time_system_ && h.file_system == 'R') time_system_ = TimeSystem::kGlo;  // RINEX default
  if (h.has_first_obs) h.first_obs = toGps(first_obs_cal_);
}

void ObsReader::readVersionLine(std::string_view line) {
  if (lines_.hasControlBytes()) fail("binary data, expected a RINEX observation header");
  const std::string_view label = headerLabel(line);
  if (label.starts_with("CRINEX")) fail("Hatanaka-compressed RINEX; decompress it with crx2rnx first");
  if (label != "RINEX VERSION / TYPE")
    fail(fmt::format("expected 'RINEX VERSION / TYPE' in columns 61-80 of the first line, found '{}'",
                     printable(label)));
  double version = 0.0;
  if (parseDouble(line, 0, 9, version) != FieldStatus::kValue)
    fail(
        fmt::format("expected the RINEX version in columns 1-9, found '{}'", printable(field(line, 0, 9))));
  const char type = field(line, 20, 1).empty() ? ' ' : line[20];
  if (type != 'O') {
    const bool nav = type == 'N' || type == 'G' || type == 'H' || type == 'B' || type == 'L';
    fail(fmt::format("file type '{}' in column 21 is {}, expected 'O' (observation data)",
                     printable(std::string_view(&type, 1)),
                     nav ? "navigation data" : "not observation data"));
  }
  if (version < 2.0 || version >= 5.0)
    fail(fmt::format("RINEX version {:.2f} is not supported (2.xx, 3.xx)", version));
  v2_ = version < 3.0;
  bds_b1_is_band1_ = !v2_ && version < 3.025;
  data_.header.version = version;
  char sys = field(line, 40, 1).empty() ? ' ' : line[40];
  if (sys == ' ') sys = 'G';  // RINEX 2: blank means GPS
  if (sys != 'M' && !systemFromChar(sys))
    fail(fmt::format("unknown satellite system '{}' in column 41", printable(std::string_view(&sys, 1))));
  data_.header.file_system = sys;
}

void ObsReader::readVector(std::string_view line, Eigen::Vector3d& v, std::string_view what) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const auto x = parseDouble(line, static_cast<std::size_t>(14 * i), 14);
    if (!x)
      return headerWarn(fmt::format("{}: expected three F14.4 numbers, found '{}'", what,
                                    printable(field(line, 0, 42), 42)));
    out[i] = *x;
  }
  v = out;
}

void ObsReader::headerRecord(std::string_view line, std::string_view label, ObsHeader& h) {
  if (label == "SYS / # / OBS TYPES") return obsTypesV3(line, h);
  if (label == "# / TYPES OF OBSERV") return obsTypesV2(line);
  if (pending_types_ > 0)
    fail(fmt::format("observation types of system {} end early: {} more expected", pending_sys_,
                     pending_types_));
  if (label == "MARKER NAME")
    h.marker_name = trim(field(line, 0, 60));
  else if (label == "REC # / TYPE / VERS")
    h.receiver_type = trim(field(line, 20, 20));
  else if (label == "ANT # / TYPE")
    h.antenna_type = trim(field(line, 20, 20));
  else if (label == "PGM / RUN BY / DATE")
    h.program = trim(field(line, 0, 20));
  else if (label == "APPROX POSITION XYZ")
    readVector(line, h.approx_pos, label);
  else if (label == "ANTENNA: DELTA H/E/N")
    readVector(line, h.antenna_delta_hen, label);
  else if (label == "SYS / PHASE SHIFT")
    phaseShift(line, h);
  else if (label == "GLONASS SLOT / FRQ #")
    glonassSlots(line, h);
  else if (label == "SYS / SCALE FACTOR")
    scaleFactor(line);
  else if (label == "TIME OF FIRST OBS")
    firstObs(line, h);
  else if (label == "INTERVAL") {
    if (parseDouble(line, 0, 10, h.interval_s) == FieldStatus::kBad)
      headerWarn(
          fmt::format("INTERVAL: expected F10.3 seconds, found '{}'", printable(field(line, 0, 10))));
  } else if (label == "LEAP SECONDS") {
    if (parseInt(line, 0, 6, h.leap_seconds) == FieldStatus::kBad)
      headerWarn(fmt::format("LEAP SECONDS: expected I6, found '{}'", printable(field(line, 0, 6))));
  }
}

void ObsReader::obsTypesV3(std::string_view line, ObsHeader& h) {
  if (v2_) return;
  std::size_t col = 7;
  if (!line.empty() && line[0] != ' ') {
    if (pending_types_ > 0)
      fail(fmt::format("observation types of system {} end early: {} more expected", pending_sys_,
                       pending_types_));
    const char sys = line[0];
    if (!systemFromChar(sys))
      fail(fmt::format("unknown satellite system '{}' in SYS / # / OBS TYPES",
                       printable(std::string_view(&sys, 1))));
    if (h.obs_types.count(sys)) fail(fmt::format("second SYS / # / OBS TYPES record for system {}", sys));
    int n = 0;
    if (parseInt(line, 3, 3, n) != FieldStatus::kValue || n < 0 || n > kMaxObsTypes)
      fail(fmt::format("SYS / # / OBS TYPES: expected a count 0-{} in columns 4-6, found '{}'",
                       kMaxObsTypes, printable(field(line, 3, 3))));
    pending_sys_ = sys;
    pending_types_ = n;
    h.obs_types[sys].reserve(static_cast<std::size_t>(n));
  } else if (pending_types_ == 0) {
    fail("SYS / # / OBS TYPES continuation line without a record it continues");
  }
  auto& types = h.obs_types[pending_sys_];
  for (int i = 0; i < kV3TypesPerLine && pending_types_ > 0; ++i, col += 4, --pending_types_) {
    const std::string_view code = trim(field(line, col, 3));
    if (code.empty())
      fail(fmt::format(
          "SYS / # / OBS TYPES: system {} expects {} more types, found a blank in columns {}-{}",
          pending_sys_, pending_types_, col + 1, col + 3));
    types.push_back(normaliseV3Code(pending_sys_, code));
  }
}

void ObsReader::obsTypesV2(std::string_view line) {
  if (!v2_) return;
  if (!isBlank(field(line, 0, 6))) {
    if (!v2_types_.empty()) fail("second '# / TYPES OF OBSERV' record");
    int n = 0;
    if (parseInt(line, 0, 6, n) != FieldStatus::kValue || n < 1 || n > kMaxObsTypes)
      fail(fmt::format("# / TYPES OF OBSERV: expected a count 1-{} in columns 1-6, found '{}'",
                       kMaxObsTypes, printable(field(line, 0, 6))));
    pending_sys_ = ' ';
    pending_types_ = n;
    v2_count_ = n;
  } else if (pending_types_ == 0) {
    fail("# / TYPES OF OBSERV continuation line without a record it continues");
  }
  for (int i = 0; i < kV2TypesPerLine && pending_types_ > 0; ++i, --pending_types_) {
    const std::string_view code = trim(field(line, static_cast<std::size_t>(6 + 6 * i), 6));
    if (code.size() != 2)
      fail(
          fmt::format("# / TYPES OF OBSERV: expected {} more two-letter types, found '{}' in columns {}-{}",
                      pending_types_, printable(code), 7 + 6 * i, 12 + 6 * i));
    v2_types_.emplace_back(code);
  }
}

std::string ObsReader::normaliseV3Code(char sys, std::string_view code) const {
  std::string c(code);
  if (bds_b1_is_band1_ && sys == 'C' && c.size() == 3 && c[1] == '1') c[1] = '2';
  return c;
}

void ObsReader::phaseShift(std::string_view line, ObsHeader& h) {
  if (line.empty() || line[0] == ' ') return;  // continuation with satellites, or no entry
  const std::string_view code = trim(field(line, 2, 3));
  if (code.empty()) return;
  double corr = 0.0;
  const FieldStatus st = parseDouble(line, 6, 8, corr);
  if (st == FieldStatus::kBad)
    return headerWarn(fmt::format("SYS / PHASE SHIFT: expected F8.5 cycles in columns 7-14, found '{}'",
                                  printable(field(line, 6, 8))));
  if (st == FieldStatus::kValue) h.phase_shifts[{line[0], normaliseV3Code(line[0], code)}] = corr;
}

void ObsReader::glonassSlots(std::string_view line, ObsHeader& h) {
  for (int i = 0; i < 8; ++i) {
    const auto col = static_cast<std::size_t>(4 + 7 * i);
    const std::string_view sat = field(line, col, 3);
    if (isBlank(sat)) break;
    const auto id = SatId::parse(sat);
    int k = 0;
    if (!id || id->sys != System::GLO || parseInt(line, col + 4, 2, k) != FieldStatus::kValue || k < -7 ||
        k > 13)
      return headerWarn(fmt::format("GLONASS SLOT / FRQ #: expected 'Rnn kk' in columns {}-{}, found '{}'",
                                    col + 1, col + 6, printable(field(line, col, 6))));
    h.glonass_slots[id->prn] = k;
  }
}

void ObsReader::scaleFactor(std::string_view line) {
  char sys = line.empty() ? ' ' : line[0];
  int factor = 0, n = 0;
  if (sys != ' ') {
    if (!systemFromChar(sys) || parseInt(line, 2, 4, factor) != FieldStatus::kValue || factor < 1)
      return headerWarn("SYS / SCALE FACTOR: expected a system and a factor 1, 10, 100 or 1000");
    scale_sys_ = sys;
    scale_ = factor;
    parseInt(line, 8, 2, n);
    if (n == 0) scale_all_[sys] = factor;
  }
  if (scale_sys_ == 0) return;
  for (int i = 0; i < 12; ++i) {
    const std::string_view code = trim(field(line, static_cast<std::size_t>(11 + 4 * i), 3));
    if (!code.empty()) scales_[{scale_sys_, normaliseV3Code(scale_sys_, code)}] = scale_;
  }
}

void ObsReader::firstObs(std::string_view line, ObsHeader& h) {
  const std::string_view ts = trim(field(line, 48, 3));
  has_time_system_ = !ts.empty();
  if (ts == "GLO")
    time_system_ = TimeSystem::kGlo;
  else if (ts == "UTC")
    time_system_ = TimeSystem::kUtc;
  else if (ts == "BDT")
    time_system_ = TimeSystem::kBdt;
  else if (!ts.empty() && ts != "GPS" && ts != "GAL" && ts != "QZS" && ts != "IRN")
    headerWarn(
        fmt::format("TIME OF FIRST OBS: unknown time system '{}', reading times as GPS", printable(ts)));
  CalendarTime c;
  const bool ok = parseInt(line, 0, 6, c.year) == FieldStatus::kValue &&
                  parseInt(line, 6, 6, c.month) == FieldStatus::kValue &&
                  parseInt(line, 12, 6, c.day) == FieldStatus::kValue &&
                  parseInt(line, 18, 6, c.hour) == FieldStatus::kValue &&
                  parseInt(line, 24, 6, c.minute) == FieldStatus::kValue &&
                  parseDouble(line, 30, 13, c.second) == FieldStatus::kValue && validDate(c);
  if (!ok)
    return headerWarn(fmt::format("TIME OF FIRST OBS: expected 5I6,F13.7 date and time, found '{}'",
                                  printable(field(line, 0, 43), 43)));
  first_obs_cal_ = c;
  h.has_first_obs = true;
}

bool ObsReader::validDate(const CalendarTime& c) {
  return c.year >= 1980 && c.year <= 2200 && c.month >= 1 && c.month <= 12 && c.day >= 1 &&
         c.day <= daysInMonth(c.year, c.month) && c.hour >= 0 && c.hour <= 23 && c.minute >= 0 &&
         c.minute <= 59 && c.second >= 0.0 && c.second < 61.0;
}

GpsTime ObsReader::toGps(const CalendarTime& c) const {
  switch (time_system_) {
    case TimeSystem::kGlo:
      return GpsTime::fromGlonass(c);
    case TimeSystem::kUtc:
      return GpsTime::fromUtc(c);
    case TimeSystem::kBdt:
      return GpsTime::fromCalendar(c) + 14.0;  // GPST = BDT + 14 s
    case TimeSystem::kGps:
      break;
  }
  return GpsTime::fromCalendar(c);
}

}  // namespace canyon::gnss::obs
