// RINEX observation data records: epoch lines, the satellites of RINEX 2 and RINEX 3 epochs,
// event and cycle-slip records, and the damage bookkeeping with its resync at the next epoch
// line. Part of the ObsReader of rinex_obs_parser.h.
#include <cmath>

#include <fmt/format.h>

#include "gnss/rinex_obs_parser.h"

namespace canyon::gnss::obs {

bool looksLikeV2Epoch(std::string_view line) {
  if (line.size() < 32 || line[28] < '0' || line[28] > '6') return false;
  if (line[26] != ' ' || line[27] != ' ') return false;
  int n = 0;
  if (parseInt(line, 29, 3, n) != FieldStatus::kValue) return false;
  return line[18] == '.' || isBlank(line.substr(0, 28));
}

void ObsReader::damage(const Damage& d) {
  diag_.warn(name_, d.line, d.reason);
  if (damaged_++ == 0) {
    first_damage_line_ = d.line;
    first_damage_ = d.reason;
  }
}

bool ObsReader::isEpochLine(std::string_view line) const {
  return v2_ ? looksLikeV2Epoch(line) : (!line.empty() && line[0] == '>');
}

void ObsReader::resync() {
  std::string_view line;
  while (lines_.next(line))
    if (isEpochLine(line)) return lines_.unget();
}

std::string_view ObsReader::nextRecordLine(std::size_t epoch_line, const char* what, int index, int count) {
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

void ObsReader::readData() {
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

void ObsReader::readEpoch(std::string_view line) {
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

CalendarTime ObsReader::epochTime(std::string_view line, std::size_t at) const {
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

void ObsReader::skipEventRecords(std::size_t at, int count) {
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

SatId ObsReader::satId(std::string_view f, std::size_t line, std::size_t col, bool blank_is_gps) const {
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

void ObsReader::checkRepeat(SatId id, std::size_t line) {
  const std::size_t bit = static_cast<std::size_t>(systemIndex(id.sys)) * 100 + id.prn;
  if (seen_.test(bit))
    throw Damage{line, fmt::format("satellite {} listed twice in one epoch", id.toString())};
  seen_.set(bit);
}

void ObsReader::readSatsV3(std::size_t at, int count, ObsEpoch& epoch) {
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

void ObsReader::readSatsV2(std::string_view first, std::size_t at, int count, ObsEpoch& epoch) {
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

void ObsReader::beginSat(const SystemLayout& layout) {
  scratch_.assign(layout.signals.size(), SignalScratch{});
}

void ObsReader::readField(std::string_view line, std::size_t col, const Column& c, std::size_t ln,
                          System sys, std::size_t j) {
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

std::string ObsReader::typeName(System sys, std::size_t j) const {
  if (v2_) return j < v2_types_.size() ? v2_types_[j] : "?";
  const auto it = data_.header.obs_types.find(systemChar(sys));
  return it != data_.header.obs_types.end() && j < it->second.size() ? it->second[j] : "?";
}

void ObsReader::endSat(SatId id, const SystemLayout& layout, ObsEpoch& epoch) {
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

bool ObsReader::hasValue(const SignalObs& s) {
  return !std::isnan(s.code_m) || !std::isnan(s.phase_cyc) || !std::isnan(s.doppler_hz) ||
         !std::isnan(s.cn0_dbhz);
}

}  // namespace canyon::gnss::obs
