// RINEX 2.x / 3.0x navigation reader. The header decides the layout (RINEX 2: PRN in I2 and
// the system from the file type; RINEX 3: system letter per record); records are read by fixed
// columns, decoded in nav_records.cpp, and a damaged record is skipped up to the next line that
// looks like a record start.
#include <algorithm>
#include <fstream>
#include <istream>
#include <optional>

#include <fmt/format.h>

#include "gnss/nav_fields.h"
#include "gnss/nav_records.h"
#include "gnss/rinex_common.h"
#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

using nav::headerLabel;
using nav::parseInt;
using nav::parseReal;

constexpr double kMaxDamagedShare = 0.2;  // as for observation files (rinex_obs.h)
constexpr std::size_t kFieldWidth = 19;

struct Layout {
  double version = 0.0;
  bool v3 = false;
  char file_sys = ' ';            ///< system letter of the header (column 41), 'M' for mixed
  System rinex2_sys = System::GPS;  ///< RINEX 2: the one system of the file
};

/// RINEX 3: "G05 2024 ..."; RINEX 2: " 5 05  4 ..." (I2 PRN, I2 year).
bool isRecordStart(std::string_view l, const Layout& lay) {
  if (lay.v3) {
    return l.size() >= 23 && systemFromChar(l[0]).has_value() && (l[1] == ' ' || isDigit(l[1])) &&
           isDigit(l[2]) && l[3] == ' ' && isDigit(l[4]) && isDigit(l[5]) && isDigit(l[6]) &&
           isDigit(l[7]);
  }
  return l.size() >= 22 && (l[0] == ' ' || isDigit(l[0])) && isDigit(l[1]) && l[2] == ' ' &&
         (l[3] == ' ' || isDigit(l[3])) && isDigit(l[4]) && l[5] == ' ';
}

/// Labels that RINEX 2/3 navigation headers use; a line with another label that looks like a
/// record start means END OF HEADER is missing.
bool isKnownLabel(std::string_view label) {
  for (const char* k : {"PGM / RUN BY / DATE", "COMMENT", "ION ALPHA", "ION BETA", "DELTA-UTC",
                        "CORR TO SYSTEM TIME", "LEAP SECONDS", "IONOSPHERIC CORR", "TIME SYSTEM CORR",
                        "D-UTC", "MERGED FILE", "DOI", "LICENSE OF USE", "STATION INFORMATION"})
    if (label.rfind(k, 0) == 0) return true;
  return false;
}

bool isContinuation(std::string_view l, const Layout& lay) {
  const std::size_t indent = lay.v3 ? 4 : 3;
  return l.size() >= indent && l.substr(0, indent).find_first_not_of(' ') == std::string_view::npos;
}

class NavReader {
 public:
  NavReader(std::istream& in, const std::string& name, Diagnostics& diag)
      : lines_(in), name_(name), diag_(diag) {}

  NavData read() {
    readHeader();
    readBody();
    return std::move(nav_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& why) { throw InputError(name_, line, why); }

  void readHeader();
  void headerLine(std::string_view line, std::string_view label);
  bool readKlobuchar(std::string_view line, std::size_t start, std::array<double, 4>& out);
  void readBody();
  void readRecord(const std::string& first);
  void damaged(std::size_t line, const std::string& why) {
    if (damaged_ == 0) first_damaged_line_ = line;
    ++damaged_;
    diag_.warn(name_, line, why);
  }

  nav::LineReader lines_;
  const std::string& name_;
  Diagnostics& diag_;
  NavData nav_;
  Layout lay_;
  bool have_gps_a_ = false, have_gps_b_ = false, have_bds_a_ = false, have_bds_b_ = false;
  std::size_t good_ = 0, damaged_ = 0, first_damaged_line_ = 0;
  bool resync_ = false;  // skipping lines after a damaged record
};

void NavReader::readHeader() {
  std::string line;
  if (!lines_.next(line)) fail(0, "empty file");
  if (headerLabel(line).rfind("RINEX VERSION / TYPE", 0) != 0)
    fail(1, "not a RINEX file (first line is not RINEX VERSION / TYPE)");
  if (!parseReal(field(line, 0, 9), lay_.version) || lay_.version < 1.0 || lay_.version >= 5.0)
    fail(1, "unreadable RINEX version");
  if (lay_.version >= 4.0) fail(1, "RINEX 4 navigation files are not supported");
  lay_.v3 = lay_.version >= 3.0;
  const char type = line.size() > 20 ? line[20] : ' ';
  lay_.file_sys = line.size() > 40 ? line[40] : ' ';
  switch (type) {
    case 'N':
      if (!lay_.v3 && (lay_.file_sys == 'E' || lay_.file_sys == 'C' || lay_.file_sys == 'J'))
        lay_.rinex2_sys = *systemFromChar(lay_.file_sys);
      break;
    case 'G': lay_.rinex2_sys = System::GLO; break;
    case 'H': lay_.rinex2_sys = System::SBS; break;
    case 'E':
    case 'L': lay_.rinex2_sys = System::GAL; break;
    case 'O': fail(1, "an observation file, not a navigation file");
    case 'M': fail(1, "a meteorological file, not a navigation file");
    case 'C': fail(1, "a clock file, not a navigation file");
    default: fail(1, fmt::format("not a navigation file (type '{}')", type));
  }
  if (lay_.v3 && lay_.file_sys == 'C') lay_.rinex2_sys = System::BDS;  // BeiDou-only file
  while (lines_.next(line)) {
    const std::string_view label = headerLabel(line);
    if (label.rfind("END OF HEADER", 0) == 0) {
      nav_.gps_iono.valid = have_gps_a_ && have_gps_b_;
      nav_.bds_iono.valid = have_bds_a_ && have_bds_b_;
      return;
    }
    if (isRecordStart(line, lay_) && !isKnownLabel(label)) fail(lines_.lineNo(), "missing END OF HEADER");
    headerLine(line, label);
  }
  fail(lines_.lineNo(), "missing END OF HEADER");
}

bool NavReader::readKlobuchar(std::string_view line, std::size_t start, std::array<double, 4>& out) {
  std::array<double, 4> v{};
  for (std::size_t i = 0; i < 4; ++i)
    if (!parseReal(field(line, start + 12 * i, 12), v[i])) return false;
  out = v;
  return true;
}

void NavReader::headerLine(std::string_view line, std::string_view label) {
  const std::size_t n = lines_.lineNo();
  auto bad = [&] { diag_.warn(name_, n, fmt::format("unreadable {} header line ignored", label)); };
  if (label == "ION ALPHA") {
    if (readKlobuchar(line, 2, nav_.gps_iono.alpha)) have_gps_a_ = true;
    else bad();
  } else if (label == "ION BETA") {
    if (readKlobuchar(line, 2, nav_.gps_iono.beta)) have_gps_b_ = true;
    else bad();
  } else if (label == "IONOSPHERIC CORR") {
    const std::string_view kind = field(line, 0, 4);
    // Several corrections of one kind may follow (3.04 time marks); the first one is kept.
    std::array<double, 4> v{};
    if (!readKlobuchar(line, 5, v)) return bad();
    auto take = [&](bool& have, std::array<double, 4>& dst) {
      if (!have) dst = v;
      have = true;
    };
    if (kind == "GPSA") take(have_gps_a_, nav_.gps_iono.alpha);
    else if (kind == "GPSB") take(have_gps_b_, nav_.gps_iono.beta);
    else if (kind == "BDSA") take(have_bds_a_, nav_.bds_iono.alpha);
    else if (kind == "BDSB") take(have_bds_b_, nav_.bds_iono.beta);
    else if (kind == "GAL ") nav_.gal_iono = {v[0], v[1], v[2]};
  } else if (label == "LEAP SECONDS") {
    int leap = 0;
    if (!parseInt(field(line, 0, 6), leap)) return bad();
    // RINEX 3.04 marks BDT-UTC with "BDS"; BeiDou-only files before 3.04 (e.g. HK SatRef .19b,
    // 3.02) give BDT-UTC as well (4 s in 2019). GPST - UTC = BDT - UTC + 14 s.
    const bool bds = trim(field(line, 24, 3)) == "BDS" || (lay_.file_sys == 'C' && lay_.version < 3.04);
    leap += bds ? 14 : 0;
    if (leap < 0 || leap > 100) return bad();  // checked after the conversion: what is kept re-reads
    nav_.leap_seconds = leap;
  }
}

void NavReader::readBody() {
  std::string line;
  while (lines_.next(line)) {
    if (isBlank(line)) continue;
    if (!isRecordStart(line, lay_)) {
      if (!resync_) damaged(lines_.lineNo(), "unexpected line, not a navigation record; skipped");
      resync_ = true;
      continue;
    }
    resync_ = false;
    readRecord(line);
  }
  const std::size_t total = good_ + damaged_;
  if (total == 0) fail(lines_.lineNo(), "no navigation records");
  if (static_cast<double>(damaged_) > kMaxDamagedShare * static_cast<double>(total))
    fail(first_damaged_line_, fmt::format("{} of {} navigation records damaged (first at line {})",
                                          damaged_, total, first_damaged_line_));
}

void NavReader::readRecord(const std::string& first) {
  const std::size_t start_line = lines_.lineNo();
  nav::RawRecord r;
  std::optional<SatId> sat;
  if (lay_.v3) {
    sat = SatId::parse(std::string_view(first).substr(0, 3));
  } else if (int prn = 0; parseInt(field(first, 0, 2), prn) && prn > 0) {
    sat = SatId{lay_.rinex2_sys, static_cast<uint8_t>(prn)};
  }
  const System sys = sat ? sat->sys : lay_.rinex2_sys;
  const int n_orbit = nav::orbitLines(sys, lay_.version);

  // Collect the orbit lines first so that a damaged record is always skipped whole.
  std::array<std::string, 8> orbit;
  for (int k = 0; k < n_orbit; ++k) {
    auto& l = orbit[static_cast<std::size_t>(k)];
    if (!lines_.next(l)) return damaged(start_line, "truncated record at end of file");
    if (!isContinuation(l, lay_)) {
      lines_.unget();
      resync_ = true;
      return damaged(start_line, fmt::format("truncated record: {} of {} orbit lines", k, n_orbit));
    }
  }
  auto bad = [&](const std::string& why) {
    resync_ = true;
    damaged(start_line, why);
  };
  if (!sat) return bad("unreadable satellite number");
  if (sys == System::SBS || sys == System::IRN) {
    // No orbit model for these here; counted, not warned about.
    ++nav_.skipped_records;
    ++good_;
    return;
  }
  r.sat = *sat;

  // Epoch (RINEX 3: I4 year and I2 fields; RINEX 2: I2 year and F5.1 seconds).
  CalendarTime& c = r.epoch;
  bool ok = true;
  if (lay_.v3) {
    int sec = 0;
    ok = parseInt(field(first, 4, 4), c.year) && parseInt(field(first, 9, 2), c.month) &&
         parseInt(field(first, 12, 2), c.day) && parseInt(field(first, 15, 2), c.hour) &&
         parseInt(field(first, 18, 2), c.minute) && parseInt(field(first, 21, 2), sec);
    c.second = sec;
  } else {
    ok = parseInt(field(first, 3, 2), c.year) && parseInt(field(first, 6, 2), c.month) &&
         parseInt(field(first, 9, 2), c.day) && parseInt(field(first, 12, 2), c.hour) &&
         parseInt(field(first, 15, 2), c.minute) && parseReal(field(first, 17, 5), c.second) &&
         !isBlank(field(first, 17, 5));
    c.year += c.year < 80 ? 2000 : 1900;
  }
  if (!ok || c.year < 1980 || c.year > 2100 || c.month < 1 || c.month > 12 || c.day < 1 ||
      c.day > 31 || c.hour < 0 || c.hour > 23 || c.minute < 0 || c.minute > 59 || c.second < 0.0 ||
      c.second >= 61.0)
    return bad("unreadable or invalid epoch");

  // Numbers: three on the epoch line, four per orbit line, in fixed 19-column fields.
  const std::size_t first_col = lay_.v3 ? 23 : 22, orbit_col = lay_.v3 ? 4 : 3;
  for (std::size_t i = 0; i < 3; ++i)
    if (!parseReal(field(first, first_col + kFieldWidth * i, kFieldWidth), r.v[i]))
      return bad(fmt::format("unreadable number {} of the epoch line", i + 1));
  const int n_numbers = std::min(n_orbit, 7);
  for (int k = 0; k < n_numbers; ++k) {
    const auto& l = orbit[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t idx = 3 + 4 * static_cast<std::size_t>(k) + i;
      if (!parseReal(field(l, orbit_col + kFieldWidth * i, kFieldWidth), r.v[idx]))
        return bad(fmt::format("unreadable number {} of orbit line {} (line {})", i + 1, k + 1,
                               start_line + static_cast<std::size_t>(k) + 1));
    }
  }

  std::string why;
  if (sys == System::GLO) {
    GlonassEphemeris g;
    why = nav::decodeGlonass(r, g);
    if (why.empty()) nav_.glonass.push_back(g);
  } else {
    KeplerEphemeris e;
    why = nav::decodeKepler(r, e);
    if (why.empty()) nav_.kepler.push_back(e);
  }
  if (!why.empty()) return bad(r.sat.toString() + ": " + why);
  ++good_;
}

}  // namespace

NavData readRinexNav(std::istream& in, const std::string& name, Diagnostics& diag) {
  return NavReader(in, name, diag).read();
}

NavData readRinexNav(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return readRinexNav(in, path, diag);
}

}  // namespace canyon::gnss
