#include "imu/imu_csv_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "common/time.h"

namespace canyon::imu {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line, char delim) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = line.find(delim, start);
    out.push_back(trim(line.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start)));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  return out;
}

// Header text without a trailing "[unit]".
std::string_view stripUnit(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.back() == ']') {
    const std::size_t open = s.rfind('[');
    if (open != std::string_view::npos) s = trim(s.substr(0, open));
  }
  return s;
}

bool parseDouble(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

// Decimal text times `scale` (ns per unit), exactly for plain decimals, rounded to the ns.
bool parseScaled(std::string_view s, int64_t scale, int64_t& out) {
  if (s.find_first_of("eE") != std::string_view::npos) {
    double v;
    if (!parseDouble(s, v) || std::abs(v * static_cast<double>(scale)) > 9e18) return false;
    out = std::llround(v * static_cast<double>(scale));
    return true;
  }
  bool neg = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    neg = s.front() == '-';
    s.remove_prefix(1);
  }
  const std::size_t dot = s.find('.');
  const std::string_view ip = s.substr(0, dot);
  const std::string_view fp = dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
  if (ip.empty() && fp.empty()) return false;
  int64_t whole = 0;
  for (char c : ip) {
    if (c < '0' || c > '9') return false;
    if (whole > (std::numeric_limits<int64_t>::max() / 10 - 9) / scale) return false;
    whole = whole * 10 + (c - '0');
  }
  int64_t frac = 0, unit = scale;
  bool round_up = false;
  for (char c : fp) {
    if (c < '0' || c > '9') return false;
    if (unit >= 10) {
      unit /= 10;
      frac += (c - '0') * unit;
    } else if (unit > 0) {
      round_up = c >= '5';
      unit = 0;
    }
  }
  out = whole * scale + frac + (round_up ? 1 : 0);
  if (neg) out = -out;
  return true;
}

int64_t nsPerUnit(TimeUnit u) {
  switch (u) {
    case TimeUnit::kNanoseconds: return 1;
    case TimeUnit::kMicroseconds: return 1000;
    case TimeUnit::kMilliseconds: return 1'000'000;
    case TimeUnit::kSeconds: return kNsPerSec;
  }
  return 1;
}

struct Resolved {
  int time = 0, week = -1;
  std::array<int, 3> gyro{}, accel{};
  int max_index = 0;
};

int resolveColumn(const CsvColumn& c, const std::vector<std::string_view>& header, const std::string& file,
                  std::size_t header_line) {
  if (c.name.empty()) return c.index;
  const std::string_view want = stripUnit(c.name);
  for (std::size_t i = 0; i < header.size(); ++i)
    if (stripUnit(header[i]) == want) return static_cast<int>(i);
  throw InputError(file, header_line, fmt::format("no column '{}' in the header", c.name));
}

struct Row {
  std::size_t line;
  ImuSample s;
};

struct BadLine {
  std::size_t line;
  std::string reason;
};

}  // namespace

ImuLog parseImuCsv(std::string_view text, const std::string& name, const ImuCsvFormat& format, Diagnostics& diag) {
  if (const std::string err = format.validate(); !err.empty())
    throw UsageError(fmt::format("IMU CSV format '{}': {}", format.name, err));
  if (trim(text).empty()) throw InputError(name, 0, "empty file");
  if (text.find('\0') != std::string_view::npos) throw InputError(name, 0, "binary data, not a CSV text file");

  const double gyro_scale = format.gyro_unit == GyroUnit::kDegPerSec ? kPi / 180.0 : 1.0;
  const double accel_scale = format.accel_unit == AccelUnit::kStandardGravity ? kStandardGravity : 1.0;
  const Eigen::Matrix3d R_b_s = format.axisRotation();
  const int64_t time_scale = nsPerUnit(format.time_unit);

  Resolved col;
  bool resolved = !format.has_header;
  auto resolveAll = [&](const std::vector<std::string_view>& header, std::size_t line) {
    col.time = resolveColumn(format.time, header, name, line);
    if (format.week) col.week = resolveColumn(*format.week, header, name, line);
    for (std::size_t k = 0; k < 3; ++k) {
      col.gyro[k] = resolveColumn(format.gyro[k], header, name, line);
      col.accel[k] = resolveColumn(format.accel[k], header, name, line);
    }
    col.max_index = std::max({col.time, col.week, col.gyro[0], col.gyro[1], col.gyro[2], col.accel[0],
                              col.accel[1], col.accel[2]});
    if (std::min({col.time, col.gyro[0], col.gyro[1], col.gyro[2], col.accel[0], col.accel[1], col.accel[2]}) < 0)
      throw UsageError(fmt::format("IMU CSV format '{}': a column has neither index nor name", format.name));
  };
  if (resolved) resolveAll({}, 0);

  std::vector<Row> rows;
  std::vector<BadLine> bad;
  ImuLog log;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const bool last_unterminated = nl == std::string_view::npos;
    const std::string_view line = trim(text.substr(pos, last_unterminated ? std::string_view::npos : nl - pos));
    pos = last_unterminated ? text.size() : nl + 1;
    ++line_no;
    if (line.empty()) continue;
    if (!format.comment_prefix.empty() && line.substr(0, format.comment_prefix.size()) == format.comment_prefix)
      continue;
    const auto f = split(line, format.delimiter);
    if (!resolved) {
      resolveAll(f, line_no);
      resolved = true;
      continue;
    }
    ++log.timing.lines;
    auto fail = [&](std::string reason) {
      if (last_unterminated) reason = "truncated last line (log ended mid-record): " + reason;
      bad.push_back({line_no, std::move(reason)});
    };
    if (static_cast<int>(f.size()) <= col.max_index) {
      fail(fmt::format("expected at least {} fields, found {}", col.max_index + 1, f.size()));
      continue;
    }
    Row r{line_no, {}};
    if (!parseScaled(f[static_cast<std::size_t>(col.time)], time_scale, r.s.stamp_ns)) {
      fail(fmt::format("time field '{}' is not a number", f[static_cast<std::size_t>(col.time)]));
      continue;
    }
    if (col.week >= 0) {
      double w;
      if (!parseDouble(f[static_cast<std::size_t>(col.week)], w) || w < 0 || w > 1e5 || w != std::floor(w)) {
        fail(fmt::format("GPS week field '{}' is not a week number", f[static_cast<std::size_t>(col.week)]));
        continue;
      }
      r.s.stamp_ns += static_cast<int64_t>(w) * kNsPerWeek;
    }
    r.s.stamp_ns += format.time_offset_ns;
    Eigen::Vector3d g, a;
    bool ok = true;
    for (std::size_t k = 0; k < 3 && ok; ++k) {
      const auto gf = f[static_cast<std::size_t>(col.gyro[k])];
      const auto af = f[static_cast<std::size_t>(col.accel[k])];
      if (!parseDouble(gf, g(static_cast<Eigen::Index>(k)))) {
        fail(fmt::format("gyro field '{}' is not a finite number", gf));
        ok = false;
      } else if (!parseDouble(af, a(static_cast<Eigen::Index>(k)))) {
        fail(fmt::format("accel field '{}' is not a finite number", af));
        ok = false;
      }
    }
    if (!ok) continue;
    r.s.gyro_b = R_b_s * (g * gyro_scale);
    r.s.accel_b = R_b_s * (a * accel_scale);
    rows.push_back(r);
  }
  if (!resolved) throw InputError(name, line_no, "no header line");
  log.timing.malformed = bad.size();
  const double lines = static_cast<double>(log.timing.lines);
  if (!bad.empty() && (rows.empty() || (bad.size() > 1 && static_cast<double>(bad.size()) > format.max_bad_fraction * lines)))
    throw InputError(name, bad.front().line,
                     fmt::format("unusable IMU log: {} of {} data lines malformed (first: {})", bad.size(),
                                 log.timing.lines, bad.front().reason));
  if (rows.empty()) throw InputError(name, line_no, "no IMU samples");
  for (const auto& b : bad) diag.warn(name, b.line, b.reason);

  // Nominal period: from the format, else the median of the positive intervals.
  double period = format.nominal_rate_hz > 0.0 ? 1.0 / format.nominal_rate_hz : 0.0;
  if (period == 0.0) {
    std::vector<int64_t> d;
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i].s.stamp_ns > rows[i - 1].s.stamp_ns) d.push_back(rows[i].s.stamp_ns - rows[i - 1].s.stamp_ns);
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
      period = static_cast<double>(d[d.size() / 2]) * 1e-9;
    }
  }
  log.timing.nominal_period_s = period;
  log.timing.rate_hz = period > 0.0 ? 1.0 / period : 0.0;

  log.samples.reserve(rows.size());
  for (const Row& r : rows) {
    if (!log.samples.empty()) {
      const ImuSample& prev = log.samples.back();
      if (r.s.stamp_ns == prev.stamp_ns) {
        ++log.timing.duplicates;
        diag.warn(name, r.line, fmt::format("duplicated time stamp {} ns, sample dropped", r.s.stamp_ns));
        continue;
      }
      if (r.s.stamp_ns < prev.stamp_ns) {
        ++log.timing.non_monotonic;
        diag.warn(name, r.line,
                  fmt::format("time stamp goes back by {:.6f} s, sample dropped",
                              static_cast<double>(prev.stamp_ns - r.s.stamp_ns) * 1e-9));
        continue;
      }
      const double dt = static_cast<double>(r.s.stamp_ns - prev.stamp_ns) * 1e-9;
      if (period > 0.0 && dt > format.gap_factor * period) {
        const auto missing = static_cast<std::size_t>(std::max(0.0, std::round(dt / period) - 1.0));
        log.timing.gaps.push_back({r.line, prev.stamp_ns, dt});
        log.timing.missing_samples += missing;
        diag.warn(name, r.line,
                  fmt::format("gap of {:.6f} s in the IMU samples (nominal {:.6f} s, about {} missing)", dt, period,
                              missing));
      }
    }
    log.samples.push_back(r.s);
  }
  log.timing.span_s = static_cast<double>(log.samples.back().stamp_ns - log.samples.front().stamp_ns) * 1e-9;
  return log;
}

ImuLog readImuCsv(const std::string& path, const ImuCsvFormat& format, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open IMU file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseImuCsv(ss.str(), path, format, diag);
}

}  // namespace canyon::imu
