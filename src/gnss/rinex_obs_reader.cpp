// RINEX observation reader, versions 2.10/2.11 and 3.00-3.05 (RINEX 4 observation files share
// the 3.05 layout and are read the same way).
//
// Structure: the header fixes, per system, which column of a record holds which signal (a
// "layout"); the data section is then read epoch by epoch. Damage inside an epoch throws a
// private Damage, which the epoch loop turns into a warning and a resync at the next line that
// looks like an epoch header. Only the header can make the whole file unusable, or damage in
// more than kMaxDamagedShare of the epochs.
//
// Choices worth knowing:
//  - LLI and SSI are kept for the phase of each signal (SignalObs has one pair). SSI falls back
//    to the first other field of the signal that carries one; LLI of code/Doppler is dropped.
//  - A signal with no value at all is dropped, and so is a satellite left without signals.
//  - Event records (flags 2-5) and cycle-slip records (flag 6) are skipped, not interpreted;
//    header records inside a flag-4 event do not change the layout.
//  - RINEX 2 "WAVELENGTH FACT L1/2" is ignored (half-cycle phase of old codeless receivers).
//  - Epoch time tags are converted from the file's time system (TIME OF FIRST OBS) to GPST.
#include <algorithm>
#include <bitset>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "gnss/rinex_common.h"
#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

constexpr std::size_t kMaxLineLength = 4096;
constexpr int kMaxSatellites = 200;  // per epoch; more is damage, not a big receiver
constexpr int kMaxObsTypes = 200;    // per system
constexpr std::size_t kMaxHeaderLines = 10000;
constexpr std::size_t kMinDamagedForError = 3;  // a share of 1 in 2 epochs is not yet a pattern
constexpr int kV2TypesPerLine = 9, kV2ObsPerLine = 5;
constexpr int kV3TypesPerLine = 13;

enum class TimeSystem { kGps, kGlo, kUtc, kBdt };

/// Where one observation column goes. signal < 0: the column is not stored (X channel
/// numbers, I ionosphere delays, codes we cannot map).
struct Column {
  int signal = -1;
  char kind = 0;  // 'C', 'L', 'D' or 'S'
  double scale = 1.0;
};

struct SystemLayout {
  bool defined = false;
  std::vector<Column> columns;
  std::vector<std::pair<char, char>> signals;  // (band, attribute)
};

/// A signal being assembled from its fields.
struct SignalScratch {
  SignalObs obs;
  uint8_t phase_ssi = 0, other_ssi = 0;
};

/// A damaged epoch: where and why.
struct Damage {
  std::size_t line;
  std::string reason;
};

/// Header labels that may follow an event record (flag 2-5); used to tell such a record from
/// an epoch line when the announced count is wrong.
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

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// RINEX 2 epoch line: " yy mm dd hh mm ss.sssssss  f nnn" (date may be blank for events).
/// Observation lines never match: their decimal points sit at columns 10, 26, 42, ...
bool looksLikeV2Epoch(std::string_view line) {
  if (line.size() < 32 || line[28] < '0' || line[28] > '6') return false;
  if (line[26] != ' ' || line[27] != ' ') return false;
  int n = 0;
  if (parseInt(line, 29, 3, n) != FieldStatus::kValue) return false;
  return line[18] == '.' || isBlank(line.substr(0, 28));
}

int daysInMonth(int y, int m) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : kDays[m - 1];
}

/// Maps a RINEX 2 code ("C1", "P2", "L5") to RINEX 3 for a system; nullopt if it has none.
/// The phase, Doppler and SNR of a band take the attribute of its pseudorange, preferring C/A
/// on L1 and P(Y) on L2, so a file with C1, L1, C2, L2 and no P2 pairs L2 with C2 as L2C.
std::optional<std::string> mapV2Code(std::string_view code, System sys, const std::vector<std::string>& all) {
  if (code.size() != 2) return std::nullopt;
  const char type = code[0], band = code[1];
  const char kind = type == 'P' ? 'C' : type;
  if (kind != 'C' && kind != 'L' && kind != 'D' && kind != 'S') return std::nullopt;
  const auto has = [&](const char* c) { return std::find(all.begin(), all.end(), c) != all.end(); };
  char out_band = band, attr = 0;
  switch (sys) {
    case System::GPS:
    case System::GLO: {
      const char precise = sys == System::GPS ? 'W' : 'P';
      if (band == '1') {
        const char tracked = has("C1") || !has("P1") ? 'C' : precise;
        attr = type == 'C' ? 'C' : type == 'P' ? precise : tracked;
      } else if (band == '2') {
        const char civil = sys == System::GPS ? 'X' : 'C';
        const char tracked = has("P2") || !has("C2") ? precise : civil;
        attr = type == 'C' ? civil : type == 'P' ? precise : tracked;
      } else if (band == '5' && sys == System::GPS && type != 'P') {
        attr = 'X';
      }
      break;
    }
    case System::GAL:
    case System::QZS:
    case System::SBS:
      if (type == 'P') break;
      attr = (sys != System::GAL && band == '1') ? 'C' : 'X';
      break;
    case System::BDS:  // RINEX 2.12 draft: B1 written as band 1 or 2
      if (type == 'P') break;
      out_band = band == '1' ? '2' : band;
      attr = 'I';
      break;
    case System::IRN:
      if (type != 'P') attr = 'A';
      break;
  }
  if (attr == 0 || carrierFrequency(sys, out_band) == 0.0) return std::nullopt;
  return std::string{kind, out_band, attr};
}

class ObsReader {
 public:
  ObsReader(std::istream& in, const std::string& name, Diagnostics& diag)
      : lines_(in, kMaxLineLength), name_(name), diag_(diag) {}

  ObsData read() {
    readHeader();
    readData();
    if (v2_) v2HeaderTypes();
    const std::size_t total = damaged_ + data_.epochs.size();
    if (damaged_ > 0 && (data_.epochs.empty() ||
                         (damaged_ >= kMinDamagedForError &&
                          static_cast<double>(damaged_) > kMaxDamagedShare * static_cast<double>(total))))
      throw InputError(name_, first_damage_line_,
                       fmt::format("{} of {} epochs damaged, more than can be trusted; first: {}", damaged_,
                                   total, first_damage_));
    return std::move(data_);
  }

 private:
  // ---- header ----
  [[noreturn]] void fail(std::string reason) const {
    throw InputError(name_, lines_.lineNumber(), std::move(reason));
  }
  void headerWarn(std::string reason) { diag_.warn(name_, lines_.lineNumber(), std::move(reason)); }

  void readHeader() {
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

  void readVersionLine(std::string_view line) {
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

  void readVector(std::string_view line, Eigen::Vector3d& v, std::string_view what) {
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

  void headerRecord(std::string_view line, std::string_view label, ObsHeader& h) {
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

  void obsTypesV3(std::string_view line, ObsHeader& h) {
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

  void obsTypesV2(std::string_view line) {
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

  /// RINEX 3.00-3.02 wrote BeiDou B1I as band 1; 3.03 moved it to band 2 (band 1 is B1C now).
  std::string normaliseV3Code(char sys, std::string_view code) const {
    std::string c(code);
    if (bds_b1_is_band1_ && sys == 'C' && c.size() == 3 && c[1] == '1') c[1] = '2';
    return c;
  }

  void phaseShift(std::string_view line, ObsHeader& h) {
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

  void glonassSlots(std::string_view line, ObsHeader& h) {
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

  void scaleFactor(std::string_view line) {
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

  void firstObs(std::string_view line, ObsHeader& h) {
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

  static bool validDate(const CalendarTime& c) {
    return c.year >= 1980 && c.year <= 2200 && c.month >= 1 && c.month <= 12 && c.day >= 1 &&
           c.day <= daysInMonth(c.year, c.month) && c.hour >= 0 && c.hour <= 23 && c.minute >= 0 &&
           c.minute <= 59 && c.second >= 0.0 && c.second < 61.0;
  }

  GpsTime toGps(const CalendarTime& c) const {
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

  /// Builds the column layout of a system from its list of RINEX 3 codes.
  void buildLayout(SystemLayout& layout, char sys, const std::vector<std::string>& codes) {
    layout.defined = true;
    layout.columns.assign(codes.size(), Column{});
    const auto all = scale_all_.find(sys);
    for (std::size_t i = 0; i < codes.size(); ++i) {
      const std::string& c = codes[i];
      if (c.size() != 3) continue;
      const char kind = c[0];
      if ((kind != 'C' && kind != 'L' && kind != 'D' && kind != 'S') || !isDigit(c[1]) || c[2] == ' ') continue;
      const std::pair<char, char> sig{c[1], c[2]};
      auto it = std::find(layout.signals.begin(), layout.signals.end(), sig);
      if (it == layout.signals.end()) it = layout.signals.insert(layout.signals.end(), sig);
      const int index = static_cast<int>(it - layout.signals.begin());
      // A code listed twice: keep the first column, so the value is not overwritten.
      const bool dup =
          std::any_of(layout.columns.begin(), layout.columns.begin() + static_cast<long>(i),
                      [&](const Column& col) { return col.signal == index && col.kind == kind; });
      if (dup) continue;
      Column& col = layout.columns[i];
      col.signal = index;
      col.kind = kind;
      if (const auto s = scales_.find({sys, c}); s != scales_.end())
        col.scale = s->second;
      else if (all != scale_all_.end())
        col.scale = all->second;
    }
  }

  void buildV3Layouts() {
    for (const auto& [sys, codes] : data_.header.obs_types)
      buildLayout(layouts_[systemIndex(*systemFromChar(sys))], sys, codes);
  }

  std::vector<std::string> v2Codes(System sys) const {
    std::vector<std::string> out;
    for (const auto& t : v2_types_) {
      const auto c = mapV2Code(t, sys, v2_types_);
      out.push_back(c ? *c : "X" + t);  // unmapped: a placeholder that no layout stores
    }
    return out;
  }

  /// RINEX 2 types, mapped, for the file's system and each system met in the data.
  void v2HeaderTypes() {
    for (int i = 0; i < kNumSystems; ++i) {
      const auto sys = static_cast<System>(i);
      if (!layouts_[i].defined && systemChar(sys) != data_.header.file_system) continue;
      auto& out = data_.header.obs_types[systemChar(sys)];
      for (auto& c : v2Codes(sys))
        if (c[0] != 'X') out.push_back(std::move(c));
    }
  }

  const SystemLayout& layoutFor(System sys) {
    SystemLayout& l = layouts_[systemIndex(sys)];
    if (v2_ && !l.defined) buildLayout(l, systemChar(sys), v2Codes(sys));
    return l;
  }

  // ---- data ----
  void damage(const Damage& d) {
    diag_.warn(name_, d.line, d.reason);
    if (damaged_++ == 0) {
      first_damage_line_ = d.line;
      first_damage_ = d.reason;
    }
  }

  bool isEpochLine(std::string_view line) const {
    return v2_ ? looksLikeV2Epoch(line) : (!line.empty() && line[0] == '>');
  }

  /// Skips to the next line that looks like an epoch header and leaves it to be read next.
  void resync() {
    std::string_view line;
    while (lines_.next(line))
      if (isEpochLine(line)) return lines_.unget();
  }

  /// Next line of the epoch that began at `epoch_line`; an epoch header there means the
  /// epoch was cut short.
  std::string_view nextRecordLine(std::size_t epoch_line, const char* what, int index, int count) {
    std::string_view line;
    if (!lines_.next(line))
      throw Damage{epoch_line, fmt::format("file ends inside the epoch: expected {} {} lines, found {}",
                                           count, what, index)};
    if (isEpochLine(line)) {
      lines_.unget();
      throw Damage{epoch_line, fmt::format("epoch cut short: expected {} {} lines, found {} before the "
                                           "epoch line at line {}",
                                           count, what, index, lines_.lineNumber() + 1)};
    }
    if (lines_.clipped()) throw Damage{lines_.lineNumber(), "line longer than 4096 characters"};
    return line;
  }

  void readData() {
    std::string_view line;
    while (lines_.next(line)) {
      if (isBlank(line)) continue;
      try {
        if (!isEpochLine(line))
          throw Damage{lines_.lineNumber(), fmt::format("expected an epoch line ({}), found '{}'",
                                                        v2_ ? "' yy mm dd hh mm ss.sssssss  f nnn'"
                                                            : "'> yyyy mm dd hh mm ss.sssssss  f nnn'",
                                                        printable(line))};
        readEpoch(line);
      } catch (const Damage& d) {
        damage(d);
        resync();
      }
    }
  }

  void readEpoch(std::string_view line) {
    const std::size_t at = lines_.lineNumber();
    if (lines_.clipped()) throw Damage{at, "line longer than 4096 characters"};
    // Column offsets of the two epoch-line layouts (RINEX 2 / RINEX 3).
    const std::size_t c_flag = v2_ ? 28 : 31, c_count = c_flag + 1;
    const char flag_char = field(line, c_flag, 1).empty() ? ' ' : line[c_flag];
    if (flag_char < '0' || flag_char > '6')
      throw Damage{at, fmt::format("expected an epoch flag 0-6 in column {}, found '{}'", c_flag + 1,
                                   printable(std::string_view(&flag_char, 1)))};
    const int flag = flag_char - '0';
    int count = 0;
    const FieldStatus cs = parseInt(line, c_count, 3, count);
    if (cs == FieldStatus::kBad || count < 0 || (flag <= 1 && cs == FieldStatus::kBlank))
      throw Damage{at, fmt::format("expected a satellite or record count in columns {}-{}, found '{}'",
                                   c_count + 1, c_count + 3, printable(field(line, c_count, 3)))};
    if (flag >= 2 && flag <= 5) return skipEventRecords(at, count);
    if (count > kMaxSatellites)
      throw Damage{at, fmt::format("satellite count {} in columns {}-{} is impossible (at most {})", count,
                                   c_count + 1, c_count + 3, kMaxSatellites)};
    if (flag == 6 && !v2_) {  // cycle-slip records: one line per satellite, not interpreted
      for (int i = 0; i < count; ++i) nextRecordLine(at, "cycle-slip", i, count);
      return;
    }
    ObsEpoch epoch;
    epoch.flag = flag;
    epoch.time = toGps(epochTime(line, at));
    // The format resolves 0.1 us; a finer tag (a sloppy writer's extra digits) is rounded so
    // that equal tags stay equal and written files read back the same.
    epoch.time.ns = (epoch.time.ns + (epoch.time.ns >= 0 ? 50 : -50)) / 100 * 100;
    const std::size_t c_clock = v2_ ? 68 : 41, w_clock = v2_ ? 12 : 15;
    if (parseDouble(line, c_clock, w_clock, epoch.rx_clock_offset_s) == FieldStatus::kBad)
      throw Damage{at, fmt::format("expected the receiver clock offset in columns {}-{}, found '{}'",
                                   c_clock + 1, c_clock + w_clock, printable(field(line, c_clock, w_clock)))};
    epoch.sats.reserve(static_cast<std::size_t>(count));
    if (v2_)
      readSatsV2(line, at, count, epoch);
    else
      readSatsV3(at, count, epoch);
    if (flag == 6) return;  // RINEX 2 cycle-slip records have the data layout; dropped
    if (!data_.epochs.empty() && epoch.time <= data_.epochs.back().time)
      throw Damage{at, fmt::format("epoch {} is {} the previous epoch {}; dropped", epoch.time.toString(7),
                                   epoch.time == data_.epochs.back().time ? "a repeat of" : "earlier than",
                                   data_.epochs.back().time.toString(7))};
    data_.epochs.push_back(std::move(epoch));
  }

  CalendarTime epochTime(std::string_view line, std::size_t at) const {
    CalendarTime c;
    bool ok;
    if (v2_) {
      ok = parseInt(line, 1, 2, c.year) == FieldStatus::kValue;
      c.year += c.year >= 80 ? 1900 : 2000;
      ok = ok && parseInt(line, 4, 2, c.month) == FieldStatus::kValue &&
           parseInt(line, 7, 2, c.day) == FieldStatus::kValue &&
           parseInt(line, 10, 2, c.hour) == FieldStatus::kValue &&
           parseInt(line, 13, 2, c.minute) == FieldStatus::kValue &&
           parseDouble(line, 15, 11, c.second) == FieldStatus::kValue;
    } else {
      ok = parseInt(line, 2, 4, c.year) == FieldStatus::kValue &&
           parseInt(line, 7, 2, c.month) == FieldStatus::kValue &&
           parseInt(line, 10, 2, c.day) == FieldStatus::kValue &&
           parseInt(line, 13, 2, c.hour) == FieldStatus::kValue &&
           parseInt(line, 16, 2, c.minute) == FieldStatus::kValue &&
           parseDouble(line, 18, 11, c.second) == FieldStatus::kValue;
    }
    if (!ok || !validDate(c))
      throw Damage{at, fmt::format("expected a valid date and time ({}) in columns 1-{}, found '{}'",
                                   v2_ ? "yy mm dd hh mm ss.sssssss" : "> yyyy mm dd hh mm ss.sssssss",
                                   v2_ ? 26 : 29, printable(field(line, 0, v2_ ? 26 : 29), 29))};
    return c;
  }

  /// Flags 2-5 announce `count` special records (header lines); they are skipped.
  void skipEventRecords(std::size_t at, int count) {
    std::string_view line;
    for (int i = 0; i < count; ++i) {
      if (!lines_.next(line))
        throw Damage{at, fmt::format("file ends inside an event record: expected {} header lines, found {}",
                                     count, i)};
      if (v2_ ? looksLikeV2Epoch(line) && !isKnownHeaderLabel(headerLabel(line)) : line.starts_with(">")) {
        lines_.unget();
        throw Damage{at, fmt::format("event record announces {} header lines, found an epoch line after {}",
                                     count, i)};
      }
    }
  }

  SatId satId(std::string_view f, std::size_t line, std::size_t col, bool blank_is_gps) const {
    const char c = f.empty() ? ' ' : f[0];
    std::optional<System> sys = c == ' ' && blank_is_gps ? std::optional(System::GPS) : systemFromChar(c);
    int prn = 0;
    if (!sys)
      throw Damage{line,
                   fmt::format("unknown satellite system '{}' in column {} (expected one of G R E C J S I)",
                               printable(f.substr(0, 1)), col + 1)};
    if (parseInt(f, 1, 2, prn) != FieldStatus::kValue || prn < 1 || prn > 99)
      throw Damage{line, fmt::format("expected a satellite number 01-99 in columns {}-{}, found '{}'",
                                     col + 2, col + 3, printable(f))};
    return SatId{*sys, static_cast<uint8_t>(prn)};
  }

  void checkRepeat(SatId id, std::size_t line) {
    const std::size_t bit = static_cast<std::size_t>(systemIndex(id.sys)) * 100 + id.prn;
    if (seen_.test(bit))
      throw Damage{line, fmt::format("satellite {} listed twice in one epoch", id.toString())};
    seen_.set(bit);
  }

  void readSatsV3(std::size_t at, int count, ObsEpoch& epoch) {
    seen_.reset();
    for (int i = 0; i < count; ++i) {
      const std::string_view line = nextRecordLine(at, "satellite", i, count);
      const std::size_t ln = lines_.lineNumber();
      const SatId id = satId(field(line, 0, 3), ln, 0, false);
      checkRepeat(id, ln);
      const SystemLayout& layout = layoutFor(id.sys);
      if (!layout.defined)
        throw Damage{ln, fmt::format("satellite {} of a system without SYS / # / OBS TYPES", id.toString())};
      beginSat(layout);
      for (std::size_t j = 0; j < layout.columns.size(); ++j) {
        const std::size_t col = 3 + 16 * j;
        if (col >= line.size()) break;
        readField(line, col, layout.columns[j], ln, id.sys, j);
      }
      endSat(id, layout, epoch);
    }
  }

  void readSatsV2(std::string_view first, std::size_t at, int count, ObsEpoch& epoch) {
    // The satellite list: 12 on the epoch line, 12 more on each continuation line.
    sat_list_.clear();
    seen_.reset();
    std::string_view line = first;
    for (int i = 0; i < count; ++i) {
      if (i > 0 && i % 12 == 0) {
        line = nextRecordLine(at, "satellite-list", i / 12, (count + 11) / 12);
        if (!isBlank(field(line, 0, 32)))
          throw Damage{
              lines_.lineNumber(),
              fmt::format(
                  "expected the satellite list to continue ({} satellites) after 32 blanks, found '{}'",
                  count, printable(line))};
      }
      const std::size_t col = 32 + 3 * static_cast<std::size_t>(i % 12);
      const SatId id = satId(field(line, col, 3), lines_.lineNumber(), col, true);
      checkRepeat(id, lines_.lineNumber());
      sat_list_.push_back(id);
    }
    const int per_sat = (v2_count_ + kV2ObsPerLine - 1) / kV2ObsPerLine;
    for (int i = 0; i < count; ++i) {
      const SatId id = sat_list_[static_cast<std::size_t>(i)];
      const SystemLayout& layout = layoutFor(id.sys);
      beginSat(layout);
      for (int k = 0; k < per_sat; ++k) {
        line = nextRecordLine(at, "observation", i * per_sat + k, count * per_sat);
        for (std::size_t m = 0; m < kV2ObsPerLine; ++m) {
          const std::size_t j = static_cast<std::size_t>(k * kV2ObsPerLine) + m;
          if (j >= layout.columns.size() || 16 * m >= line.size()) break;
          readField(line, 16 * m, layout.columns[j], lines_.lineNumber(), id.sys, j);
        }
      }
      endSat(id, layout, epoch);
    }
  }

  void beginSat(const SystemLayout& layout) { scratch_.assign(layout.signals.size(), SignalScratch{}); }

  /// One F14.3 value with its LLI and SSI digits.
  void readField(std::string_view line, std::size_t col, const Column& c, std::size_t ln, System sys,
                 std::size_t j) {
    double v = kNaN;
    const FieldStatus st = parseFixed(line, col, 14, 3, v);
    const char lli = col + 14 < line.size() ? line[col + 14] : ' ';
    const char ssi = col + 15 < line.size() ? line[col + 15] : ' ';
    if (st == FieldStatus::kBad || (lli != ' ' && !isDigit(lli)) || (ssi != ' ' && !isDigit(ssi)))
      throw Damage{
          ln, fmt::format(
                  "expected an F14.3 value with LLI and SSI digits ({} of {}) in columns {}-{}, found '{}'",
                  typeName(sys, j), systemChar(sys), col + 1, col + 16, printable(field(line, col, 16)))};
    if (c.signal < 0) return;
    SignalScratch& s = scratch_[static_cast<std::size_t>(c.signal)];
    const auto ssi_v = static_cast<uint8_t>(ssi == ' ' ? 0 : ssi - '0');
    if (c.scale != 1.0) v /= c.scale;
    switch (c.kind) {
      case 'C':
        s.obs.code_m = v;
        break;
      case 'L':
        s.obs.phase_cyc = v;
        s.obs.lli = static_cast<uint8_t>(lli == ' ' ? 0 : lli - '0');
        s.phase_ssi = ssi_v;
        return;
      case 'D':
        s.obs.doppler_hz = v;
        break;
      case 'S':
        s.obs.cn0_dbhz = v;
        break;
      default:
        return;
    }
    if (s.other_ssi == 0) s.other_ssi = ssi_v;
  }

  std::string typeName(System sys, std::size_t j) const {
    if (v2_) return j < v2_types_.size() ? v2_types_[j] : "?";
    const auto it = data_.header.obs_types.find(systemChar(sys));
    return it != data_.header.obs_types.end() && j < it->second.size() ? it->second[j] : "?";
  }

  void endSat(SatId id, const SystemLayout& layout, ObsEpoch& epoch) {
    std::size_t n = 0;
    for (const auto& s : scratch_) n += hasValue(s.obs);
    if (n == 0) return;
    SatObs sat;
    sat.sat = id;
    sat.signals.reserve(n);
    for (std::size_t k = 0; k < scratch_.size(); ++k) {
      SignalScratch& s = scratch_[k];
      if (!hasValue(s.obs)) continue;
      s.obs.band = layout.signals[k].first;
      s.obs.attr = layout.signals[k].second;
      s.obs.ssi = s.phase_ssi != 0 ? s.phase_ssi : s.other_ssi;
      sat.signals.push_back(s.obs);
    }
    epoch.sats.push_back(std::move(sat));
  }

  static bool hasValue(const SignalObs& s) {
    return !std::isnan(s.code_m) || !std::isnan(s.phase_cyc) || !std::isnan(s.doppler_hz) ||
           !std::isnan(s.cn0_dbhz);
  }

  LineReader lines_;
  const std::string& name_;
  Diagnostics& diag_;
  ObsData data_;
  bool v2_ = false;
  bool bds_b1_is_band1_ = false;
  TimeSystem time_system_ = TimeSystem::kGps;
  bool has_time_system_ = false;
  CalendarTime first_obs_cal_;
  // Header records spread over continuation lines.
  char pending_sys_ = ' ';
  int pending_types_ = 0;
  std::vector<std::string> v2_types_;
  int v2_count_ = 0;
  char scale_sys_ = 0;
  int scale_ = 1;
  std::map<std::pair<char, std::string>, int> scales_;
  std::map<char, int> scale_all_;
  std::array<SystemLayout, kNumSystems> layouts_;
  // Per-epoch scratch, reused to keep the hot loop free of allocations.
  std::vector<SignalScratch> scratch_;
  std::vector<SatId> sat_list_;
  std::bitset<kNumSystems * 100> seen_;
  // Damage bookkeeping.
  std::size_t damaged_ = 0, first_damage_line_ = 0;
  std::string first_damage_;
};

}  // namespace

ObsData readRinexObs(std::istream& in, const std::string& name, Diagnostics& diag) {
  return ObsReader(in, name, diag).read();
}

ObsData readRinexObs(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  return readRinexObs(in, path, diag);
}

}  // namespace canyon::gnss
