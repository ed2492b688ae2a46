// CSV trajectory readers: the dataset truth.csv and canyon's own .csv (columns mapped by name
// from the header, so a column added later does not break old readers), and headerless
// week,tow,lat,lon,h rows.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/reader_impl.h"
#include "solution/writer_impl.h"

namespace canyon::detail {
namespace {

// Lower case, without a leading '#' or a trailing unit in brackets: "#timestamp [ns]" -> "timestamp".
std::string normaliseName(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '#') s.remove_prefix(1);
  if (const auto p = s.find('['); p != std::string_view::npos) s = s.substr(0, p);
  std::string o(trim(s));
  std::transform(o.begin(), o.end(), o.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return o;
}

using Columns = std::unordered_map<std::string, std::size_t>;

// One data row seen through the header's column names. An absent column or an empty field reads
// as nullopt; a field that is not a number marks the row damaged.
class Row {
 public:
  Row(const Columns& cols, std::vector<std::string_view> fields) : cols_(cols), f_(std::move(fields)) {}

  std::optional<double> num(const std::string& name) {
    const auto s = field(name);
    if (!s || s->empty()) return std::nullopt;
    const auto v = parseDouble(*s);
    if (!v) fail(fmt::format("{} '{}' is not a number", name, *s));
    return v;
  }
  std::optional<int64_t> integer(const std::string& name) {
    const auto s = field(name);
    if (!s || s->empty()) return std::nullopt;
    const auto v = parseInt(*s);
    if (!v) fail(fmt::format("{} '{}' is not an integer", name, *s));
    return v;
  }
  /// All three or none; one or two present is damage.
  std::optional<Eigen::Vector3d> vec3(const std::string& a, const std::string& b, const std::string& c) {
    const auto x = num(a), y = num(b), z = num(c);
    if (x && y && z) return Eigen::Vector3d(*x, *y, *z);
    if (x || y || z) fail(fmt::format("{}/{}/{} incomplete", a, b, c));
    return std::nullopt;
  }
  void fail(std::string why) {
    if (error_.empty()) error_ = std::move(why);
  }
  const std::string& error() const { return error_; }

 private:
  std::optional<std::string_view> field(const std::string& name) const {
    const auto it = cols_.find(name);
    if (it == cols_.end() || it->second >= f_.size()) return std::nullopt;
    return f_[it->second];
  }
  const Columns& cols_;
  std::vector<std::string_view> f_;
  std::string error_;
};

struct ColumnNames {
  const char *time_ns, *week, *tow, *x, *y, *z, *lat, *lon, *h, *vx, *vy, *vz, *qw, *qx, *qy, *qz;
};
constexpr ColumnNames kTruthNames{"timestamp", nullptr, nullptr, "p_x", "p_y", "p_z", "lat", "lon",
                                  "h",         "v_x",   "v_y",   "v_z", "q_w", "q_x", "q_y", "q_z"};
constexpr ColumnNames kCanyonNames{"gps_time_ns", "gps_week", "gps_tow_s", "x_m",    "y_m", "z_m",
                                   "lat_deg",     "lon_deg",  "h_m",       "vx_mps", "vy_mps", "vz_mps",
                                   "qw",          "qx",       "qy",        "qz"};

// Fields common to both CSV kinds: time, position, velocity, attitude.
void readCommon(Row& r, const ColumnNames& n, SolutionEpoch& e) {
  if (const auto ns = r.integer(n.time_ns)) {
    e.time = GpsTime{*ns};
  } else if (n.week != nullptr) {
    const auto w = r.num(n.week), s = r.num(n.tow);
    if (!w || !s) return r.fail("no time (gps_time_ns or gps_week and gps_tow_s)");
    if (const std::string why = checkWeekTow(*w, *s); !why.empty()) return r.fail(why);
    e.time = GpsTime::fromWeekTow(static_cast<int>(*w), *s);
  } else {
    return r.fail(fmt::format("no {}", n.time_ns));
  }
  if (const auto p = r.vec3(n.x, n.y, n.z)) {
    if (const std::string why = checkEcef(*p); !why.empty()) return r.fail(why);
    e.pos = *p;
  } else if (const auto llh = r.vec3(n.lat, n.lon, n.h)) {
    if (const std::string why = checkLatLonH(llh->x(), llh->y(), llh->z()); !why.empty()) return r.fail(why);
    e.pos = geodeticToEcef({llh->x() * kDeg, llh->y() * kDeg, llh->z()});
  } else {
    return r.fail("no position");
  }
  if (const auto v = r.vec3(n.vx, n.vy, n.vz)) {
    e.vel = *v;
    e.has_velocity = true;
  }
  const auto w = r.num(n.qw), x = r.num(n.qx), y = r.num(n.qy), z = r.num(n.qz);
  if (w && x && y && z) {
    const Eigen::Quaterniond q(*w, *x, *y, *z);
    if (!(q.norm() > 0.5 && q.norm() < 2.0)) return r.fail(fmt::format("quaternion norm {} is not 1", q.norm()));
    e.q_enu_body = q.normalized();
    e.has_attitude = true;
  } else if (w || x || y || z) {
    r.fail("quaternion incomplete");
  }
}

void readCanyonExtras(Row& r, SolutionEpoch& e) {
  e.quality = Quality::Single;
  if (const auto q = r.integer("quality")) {
    if (*q < 0 || *q > 7) return r.fail(fmt::format("quality {} is not 0..7", *q));
    e.quality = static_cast<Quality>(*q);
  }
  if (const auto n = r.integer("num_sats")) e.num_sats = static_cast<int>(std::clamp<int64_t>(*n, 0, 9999));
  if (const auto n = r.integer("num_fixed")) e.num_fixed = static_cast<int>(std::clamp<int64_t>(*n, 0, 9999));
  if (const auto v = r.num("ratio")) e.ratio = *v;
  if (const auto v = r.num("age_s")) e.age_s = *v;
  if (const auto v = r.num("gdop")) e.gdop = *v;
  if (const auto v = r.num("clock_drift_mps")) e.clock_drift_mps = *v;
  if (const auto sd = r.vec3("sde_m", "sdn_m", "sdu_m")) {
    Eigen::Matrix3d c = sd->cwiseProduct(*sd).asDiagonal();
    if (const auto off = r.vec3("sden_m", "sdeu_m", "sdnu_m")) {
      c(0, 1) = c(1, 0) = signedSquare(off->x());
      c(0, 2) = c(2, 0) = signedSquare(off->y());
      c(1, 2) = c(2, 1) = signedSquare(off->z());
    }
    const Geodetic g = ecefToGeodetic(e.pos);
    e.pos_cov = covEnuToEcef(c, g.lat, g.lon);
  }
}

}  // namespace

std::string checkLatLonH(double lat, double lon, double h) {
  if (!(lat >= -90.0 && lat <= 90.0)) return fmt::format("latitude {} out of range", lat);
  if (!(lon >= -360.0 && lon <= 360.0)) return fmt::format("longitude {} out of range", lon);
  if (!(std::abs(h) < 1e7)) return fmt::format("height {} out of range", h);
  return {};
}

std::string checkEcef(const Eigen::Vector3d& p) {
  // Anything from the Earth's centre region or beyond GNSS orbits is not a receiver position.
  if (!(p.norm() > 1e6 && p.norm() < 1e8)) return fmt::format("ECEF position ({}, {}, {}) is not near the Earth", p.x(), p.y(), p.z());
  return {};
}

std::string checkWeekTow(double week, double tow) {
  if (!(week >= 0.0 && week <= 9999.0 && week == std::floor(week))) return fmt::format("GPS week {} invalid", week);
  if (!(tow >= 0.0 && tow < 604800.0)) return fmt::format("time of week {} out of range", tow);
  return {};
}

std::vector<SolutionEpoch> readNamedCsv(const std::vector<TextLine>& lines, TrajectoryFormat f,
                                        const std::string& name, Diagnostics& diag) {
  const ColumnNames& names = f == TrajectoryFormat::TruthCsv ? kTruthNames : kCanyonNames;
  Columns cols;
  std::size_t header_line = 0;
  RowTally tally(name, diag);
  std::vector<SolutionEpoch> out;
  for (const auto& l : lines) {
    if (trim(l.text).empty()) continue;
    if (header_line == 0) {
      header_line = l.number;
      const auto h = splitFields(l.text, ',');
      for (std::size_t i = 0; i < h.size(); ++i) cols.emplace(normaliseName(h[i]), i);
      const bool has_pos = (cols.count(names.x) && cols.count(names.y) && cols.count(names.z)) ||
                           (cols.count(names.lat) && cols.count(names.lon) && cols.count(names.h));
      if (!cols.count(names.time_ns) && !(names.week && cols.count(names.week) && cols.count(names.tow)))
        throw InputError(name, l.number, "CSV header has no time column");
      if (!has_pos) throw InputError(name, l.number, "CSV header has no position columns");
      continue;
    }
    auto fields = splitFields(l.text, ',');
    if (fields.size() < cols.size()) {
      tally.bad(l.number, fmt::format("expected {} fields, found {}", cols.size(), fields.size()));
      continue;
    }
    Row r(cols, std::move(fields));
    SolutionEpoch e;
    e.quality = Quality::Single;
    readCommon(r, names, e);
    if (f == TrajectoryFormat::CanyonCsv && r.error().empty()) readCanyonExtras(r, e);
    if (!r.error().empty()) {
      tally.bad(l.number, r.error());
      continue;
    }
    tally.good();
    out.push_back(e);
  }
  tally.finish(lines.empty() ? 0 : lines.back().number);
  return out;
}

std::vector<SolutionEpoch> readWeekTowCsv(const std::vector<TextLine>& lines, const std::string& name,
                                          Diagnostics& diag) {
  RowTally tally(name, diag);
  std::vector<SolutionEpoch> out;
  bool first = true;
  for (const auto& l : lines) {
    if (trim(l.text).empty()) continue;
    const auto f = splitFields(l.text, ',');
    if (first && !f.empty() && normaliseName(f[0]).starts_with("week")) {  // an optional header
      first = false;
      continue;
    }
    first = false;
    if (f.size() < 5) {
      tally.bad(l.number, fmt::format("expected week,tow,lat,lon,h, found {} fields", f.size()));
      continue;
    }
    std::optional<double> v[5];
    std::string why;
    for (std::size_t i = 0; i < 5 && why.empty(); ++i)
      if (!(v[i] = parseDouble(f[i]))) why = fmt::format("field {} ('{}') is not a number", i + 1, f[i]);
    if (why.empty()) why = checkWeekTow(*v[0], *v[1]);
    if (why.empty()) why = checkLatLonH(*v[2], *v[3], *v[4]);
    if (!why.empty()) {
      tally.bad(l.number, why);
      continue;
    }
    SolutionEpoch e;
    e.time = GpsTime::fromWeekTow(static_cast<int>(*v[0]), *v[1]);
    e.pos = geodeticToEcef({*v[2] * kDeg, *v[3] * kDeg, *v[4]});
    e.quality = Quality::Single;
    tally.good();
    out.push_back(e);
  }
  tally.finish(lines.empty() ? 0 : lines.back().number);
  return out;
}

}  // namespace canyon::detail
