// RINEX 3.04 observation writer.
//
// The observation types of a system are the header's (header.obs_types) when they hold every
// signal and kind present in the data, else they are derived from the data in order of first
// appearance. Flags follow the reader's conventions (rinex_obs_reader.cpp): LLI and SSI go on the
// phase field, written even with a blank value when there is no phase; SSI is repeated on code
// and Doppler values. Output is deterministic: no creation date is written.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

constexpr std::array<char, 4> kKinds{'C', 'L', 'D', 'S'};
constexpr int kTypesPerLine = 13;
constexpr char kBlank14[] = "              ";

int kindIndex(char k) {
  const auto it = std::find(kKinds.begin(), kKinds.end(), k);
  return it == kKinds.end() ? -1 : static_cast<int>(it - kKinds.begin());
}

/// A signal of one system and, per kind (C L D S), its column in the record (-1: none).
struct SignalColumns {
  char band, attr;
  std::array<int, 4> col{-1, -1, -1, -1};
  unsigned needed = 0;  // bit per kind that the data needs a column for
};

struct SystemTypes {
  bool used = false;
  std::vector<SignalColumns> signals;
  std::vector<std::string> codes;

  SignalColumns* find(char band, char attr) {
    for (auto& s : signals)
      if (s.band == band && s.attr == attr) return &s;
    return nullptr;
  }
  SignalColumns& get(char band, char attr) {
    if (SignalColumns* s = find(band, attr)) return *s;
    return signals.emplace_back(SignalColumns{band, attr});
  }
};

bool fitsF14_3(double v) { return std::isfinite(v) && v < 9999999999.9995 && v > -999999999.9995; }

/// Kinds whose column the writer needs for a signal, see the file comment.
unsigned neededKinds(const SignalObs& s) {
  unsigned k = 0;
  if (fitsF14_3(s.code_m)) k |= 1u;
  if (fitsF14_3(s.phase_cyc) || s.lli != 0) k |= 2u;
  if (fitsF14_3(s.doppler_hz)) k |= 4u;
  if (fitsF14_3(s.cn0_dbhz)) k |= 8u;
  if (s.ssi != 0 && (k & 5u) == 0) k |= 2u;  // SSI with nothing else to carry it
  return k;
}

/// Chooses each system's observation types and where each signal's values go.
std::array<SystemTypes, kNumSystems> planTypes(const ObsData& data) {
  std::array<SystemTypes, kNumSystems> types;
  for (const auto& e : data.epochs)
    for (const auto& sat : e.sats) {
      SystemTypes& t = types[systemIndex(sat.sat.sys)];
      t.used = true;
      for (const auto& s : sat.signals) t.get(s.band, s.attr).needed |= neededKinds(s);
    }
  for (int i = 0; i < kNumSystems; ++i) {
    SystemTypes& t = types[i];
    const char sys = systemChar(static_cast<System>(i));
    // The header's list, less what this writer cannot fill (channel numbers, ionosphere).
    std::vector<std::string> header;
    if (const auto it = data.header.obs_types.find(sys); it != data.header.obs_types.end())
      for (const auto& c : it->second)
        if (c.size() == 3 && kindIndex(c[0]) >= 0 && c[1] >= '0' && c[1] <= '9' && c[2] != ' ' &&
            std::find(header.begin(), header.end(), c) == header.end())
          header.push_back(c);
    if (!header.empty()) t.used = true;
    if (!t.used) continue;
    const bool covers = std::all_of(t.signals.begin(), t.signals.end(), [&](const SignalColumns& s) {
      for (int k = 0; k < 4; ++k)
        if ((s.needed >> k & 1u) &&
            std::find(header.begin(), header.end(), std::string{kKinds[k], s.band, s.attr}) == header.end())
          return false;
      return true;
    });
    if (covers) {
      t.codes = std::move(header);
    } else {
      for (const auto& s : t.signals)
        for (int k = 0; k < 4; ++k)
          if (s.needed >> k & 1u) t.codes.push_back(std::string{kKinds[k], s.band, s.attr});
    }
    for (std::size_t c = 0; c < t.codes.size(); ++c)
      t.get(t.codes[c][1], t.codes[c][2]).col[kindIndex(t.codes[c][0])] = static_cast<int>(c);
  }
  return types;
}

using Buffer = fmt::memory_buffer;

/// `s` cut or padded to `width` bytes (fmt would count UTF-8 code points, and header text read
/// from a file need not be valid UTF-8).
std::string padded(std::string_view s, std::size_t width) {
  std::string out(s.substr(0, width));
  out.resize(width, ' ');
  return out;
}

void headerLine(Buffer& b, std::string_view content, std::string_view label) {
  const std::string c = padded(content, 60);
  b.append(c.data(), c.data() + c.size());
  b.append(label.data(), label.data() + label.size());
  b.push_back('\n');
}

/// Three F14.4 numbers; zeros (unknown) when one does not fit the format.
std::string vector3(const Eigen::Vector3d& v) {
  const bool fits = (v.array().abs() < 9.99999e8).all();
  return fits ? fmt::format("{:14.4f}{:14.4f}{:14.4f}", v.x(), v.y(), v.z())
              : fmt::format("{:14.4f}{:14.4f}{:14.4f}", 0.0, 0.0, 0.0);
}

/// Time as F11.7-style seconds: rounded to 0.1 us first so the fraction never shows 60.0000000.
struct Stamp {
  CalendarTime cal;
  int sec = 0, frac7 = 0;
};

Stamp stamp(GpsTime t) {
  int64_t q = t.ns / 100, rem = t.ns % 100;
  if (rem < 0) {
    rem += 100;
    --q;
  }
  if (rem >= 50) ++q;
  const GpsTime r{q * 100};
  Stamp s;
  s.cal = r.calendar();
  const int64_t in_sec = ((r.ns % kNsPerSec) + kNsPerSec) % kNsPerSec;
  s.sec = static_cast<int>(std::floor(s.cal.second));
  s.frac7 = static_cast<int>(in_sec / 100);
  return s;
}

void timeLine(Buffer& b, GpsTime t, std::string_view label) {
  const Stamp s = stamp(t);
  headerLine(b,
             fmt::format("{:6d}{:6d}{:6d}{:6d}{:6d}{:5d}.{:07d}     GPS", s.cal.year, s.cal.month, s.cal.day,
                         s.cal.hour, s.cal.minute, s.sec, s.frac7),
             label);
}

void writeHeader(Buffer& b, const ObsData& data, const std::array<SystemTypes, kNumSystems>& types) {
  const ObsHeader& h = data.header;
  int n_sys = 0;
  char only = 'M';
  for (int i = 0; i < kNumSystems; ++i)
    if (types[i].used) {
      ++n_sys;
      only = systemChar(static_cast<System>(i));
    }
  headerLine(b,
             fmt::format("{:9.2f}{:11}{:<20}{:<20}", 3.04, "", "OBSERVATION DATA", n_sys == 1 ? only : 'M'),
             "RINEX VERSION / TYPE");
  headerLine(b, "canyon", "PGM / RUN BY / DATE");
  headerLine(b, h.marker_name, "MARKER NAME");
  headerLine(b, "", "OBSERVER / AGENCY");
  headerLine(b, padded("", 20) + padded(h.receiver_type, 20), "REC # / TYPE / VERS");
  headerLine(b, padded("", 20) + padded(h.antenna_type, 20), "ANT # / TYPE");
  headerLine(b, vector3(h.approx_pos), "APPROX POSITION XYZ");
  headerLine(b, vector3(h.antenna_delta_hen), "ANTENNA: DELTA H/E/N");
  for (int i = 0; i < kNumSystems; ++i) {
    const SystemTypes& t = types[i];
    if (!t.used) continue;
    std::string line = fmt::format("{}  {:3d}", systemChar(static_cast<System>(i)), t.codes.size());
    for (std::size_t c = 0; c < t.codes.size(); ++c) {
      if (c > 0 && c % kTypesPerLine == 0) {
        headerLine(b, line, "SYS / # / OBS TYPES");
        line.assign(6, ' ');
      }
      line += ' ';
      line += t.codes[c];
    }
    headerLine(b, line, "SYS / # / OBS TYPES");
  }
  if (n_sys == 0) headerLine(b, "G    0", "SYS / # / OBS TYPES");  // keeps the header readable
  headerLine(b, "DBHZ", "SIGNAL STRENGTH UNIT");
  if (h.interval_s > 0.0 && h.interval_s < 1e6)
    headerLine(b, fmt::format("{:10.3f}", h.interval_s), "INTERVAL");
  if (!data.epochs.empty()) {
    timeLine(b, data.epochs.front().time, "TIME OF FIRST OBS");
    timeLine(b, data.epochs.back().time, "TIME OF LAST OBS");
  } else if (h.has_first_obs) {
    timeLine(b, h.first_obs, "TIME OF FIRST OBS");
  }
  // SYS / PHASE SHIFT is mandatory since 3.01: one line per phase type, blank when unknown.
  for (int i = 0; i < kNumSystems; ++i) {
    if (!types[i].used) continue;
    const char sys = systemChar(static_cast<System>(i));
    for (const auto& c : types[i].codes) {
      if (c[0] != 'L') continue;
      const auto it = h.phase_shifts.find({sys, c});
      if (it != h.phase_shifts.end() && std::abs(it->second) < 9.999995)
        headerLine(b, fmt::format("{} {} {:8.5f}", sys, c, it->second), "SYS / PHASE SHIFT");
      else
        headerLine(b, fmt::format("{} {}", sys, c), "SYS / PHASE SHIFT");
    }
  }
  if (types[systemIndex(System::GLO)].used || !h.glonass_slots.empty()) {
    std::vector<std::pair<int, int>> slots;
    for (const auto& [slot, k] : h.glonass_slots)
      if (slot >= 1 && slot <= 99 && k >= -9 && k <= 99) slots.emplace_back(slot, k);
    std::string line = fmt::format("{:3d} ", slots.size());
    int n = 0;
    for (const auto& [slot, k] : slots) {
      if (n > 0 && n % 8 == 0) {
        headerLine(b, line, "GLONASS SLOT / FRQ #");
        line.assign(4, ' ');
      }
      line += fmt::format("R{:02d} {:2d} ", slot, k);
      ++n;
    }
    headerLine(b, line, "GLONASS SLOT / FRQ #");
    headerLine(b, "", "GLONASS COD/PHS/BIS");
  }
  if (h.leap_seconds != 0 && std::abs(h.leap_seconds) < 1000)
    headerLine(b, fmt::format("{:6d}", h.leap_seconds), "LEAP SECONDS");
  headerLine(b, "", "END OF HEADER");
}

/// One record field: F14.3 value (blank if absent or too wide), then LLI and SSI digits.
struct Cell {
  double value = kNaN;
  uint8_t lli = 0, ssi = 0;
  bool flags = false;  // write the digits even without a value
};

char digit(uint8_t d) { return d > 0 && d <= 9 ? static_cast<char>('0' + d) : ' '; }

/// F14.3 without printf: the writer's hot path. Rounds v * 1000 to an integer, which can differ
/// from printf's rounding only for values within 1e-16 of a half-millimetre tie. `v` must fit.
void putF14_3(Buffer& b, double v) {
  char buf[14];
  long long m = std::llround(v * 1000.0);
  const bool neg = m < 0;
  if (neg) m = -m;
  int i = 14;
  for (int k = 0; k < 3; ++k, m /= 10) buf[--i] = static_cast<char>('0' + m % 10);
  buf[--i] = '.';
  do {
    buf[--i] = static_cast<char>('0' + m % 10);
    m /= 10;
  } while (m > 0 && i > 0);
  if (neg && i > 0) buf[--i] = '-';
  while (i > 0) buf[--i] = ' ';
  b.append(buf, buf + 14);
}

void writeEpoch(Buffer& b, const ObsEpoch& e, std::array<SystemTypes, kNumSystems>& types,
                std::vector<Cell>& cells) {
  if (e.sats.size() > 999) throw std::runtime_error("RINEX epoch with more than 999 satellites");
  const Stamp s = stamp(e.time);
  auto out = std::back_inserter(b);
  fmt::format_to(out, "> {:4d} {:02d} {:02d} {:02d} {:02d}{:3d}.{:07d}  {:1d}{:3d}", s.cal.year, s.cal.month,
                 s.cal.day, s.cal.hour, s.cal.minute, s.sec, s.frac7, e.flag == 1 ? 1 : 0, e.sats.size());
  if (e.rx_clock_offset_s != 0.0 && std::abs(e.rx_clock_offset_s) < 9.9999999999995)
    fmt::format_to(out, "      {:15.12f}", e.rx_clock_offset_s);
  b.push_back('\n');
  for (const auto& sat : e.sats) {
    SystemTypes& t = types[systemIndex(sat.sat.sys)];
    cells.assign(t.codes.size(), Cell{});
    for (const auto& sig : sat.signals) {
      const SignalColumns* sc = t.find(sig.band, sig.attr);
      if (!sc) continue;  // cannot happen: planTypes saw every signal
      const double values[4] = {sig.code_m, sig.phase_cyc, sig.doppler_hz, sig.cn0_dbhz};
      for (int k = 0; k < 4; ++k) {
        if (sc->col[k] < 0) continue;
        Cell& c = cells[static_cast<std::size_t>(sc->col[k])];
        c.value = values[k];
        if (k == 0 || k == 2) c.ssi = sig.ssi;
        if (k == 1) {
          c.lli = sig.lli;
          c.ssi = sig.ssi;
          c.flags = true;
        }
      }
    }
    fmt::format_to(out, "{}{:02d}", systemChar(sat.sat.sys), sat.sat.prn);
    const std::size_t start = b.size();
    for (const Cell& c : cells) {
      const bool has = fitsF14_3(c.value);
      if (has)
        putF14_3(b, c.value);
      else
        b.append(kBlank14, kBlank14 + 14);
      const bool flags = has || c.flags;
      b.push_back(flags ? digit(c.lli) : ' ');
      b.push_back(flags ? digit(c.ssi) : ' ');
    }
    std::size_t end = b.size();
    while (end > start && b[end - 1] == ' ') --end;
    b.resize(end);
    b.push_back('\n');
  }
}

}  // namespace

void writeRinexObs(std::ostream& out, const ObsData& data) {
  auto types = planTypes(data);
  Buffer b;
  writeHeader(b, data, types);
  std::vector<Cell> cells;
  for (const auto& e : data.epochs) {
    writeEpoch(b, e, types, cells);
    if (b.size() > (1u << 20)) {
      out.write(b.data(), static_cast<std::streamsize>(b.size()));
      b.clear();
    }
  }
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  if (!out) throw std::runtime_error("writing RINEX observations failed");
}

void writeRinexObs(const std::string& path, const ObsData& data) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot open " + path + " for writing");
  writeRinexObs(out, data);
  out.close();
  if (!out) throw std::runtime_error("writing " + path + " failed");
}

}  // namespace canyon::gnss
