// RTKLIB .pos reader. The layout is taken from the column header line, as RTKLIB's own
// readsolopt() does: "latitude(deg)", "latitude(d'\")" or "x-ecef(m)" give the position columns
// and the word after '%' gives the time scale. Rows may carry a calendar time or "week tow".
#include <cmath>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/reader_impl.h"
#include "solution/writer_impl.h"

namespace canyon::detail {
namespace {

enum class PosLayout { Llh, LlhDms, Xyz };
enum class TimeScale { Gpst, Utc, Jst };

struct PosOptions {
  PosLayout layout = PosLayout::Llh;
  TimeScale scale = TimeScale::Gpst;
};

// Reads a '%' line; only the column header line changes the options.
void readHeaderLine(std::string_view s, PosOptions& o, const std::string& name, std::size_t line) {
  if (s.find("latitude(d'\")") != std::string_view::npos) o.layout = PosLayout::LlhDms;
  else if (s.find("latitude(deg)") != std::string_view::npos) o.layout = PosLayout::Llh;
  else if (s.find("x-ecef(m)") != std::string_view::npos) o.layout = PosLayout::Xyz;
  else if (s.find("e-baseline(m)") != std::string_view::npos)
    throw InputError(name, line, "ENU-baseline .pos files are not supported (use lat/lon/height or x/y/z-ecef output)");
  else return;
  const auto tok = splitTokens(s.substr(1));
  o.scale = TimeScale::Gpst;
  if (!tok.empty() && tok[0] == "UTC") o.scale = TimeScale::Utc;
  if (!tok.empty() && tok[0] == "JST") o.scale = TimeScale::Jst;
}

bool isIntegral(double v, double lo, double hi) { return v == std::floor(v) && v >= lo && v <= hi; }

// "yyyy/mm/dd" and "hh:mm:ss.sss" in the file's time scale.
std::optional<GpsTime> parseCalendar(std::string_view date, std::string_view tod, TimeScale scale, std::string& why) {
  const auto d = splitFields(date, '/');
  const auto t = splitFields(tod, ':');
  if (d.size() != 3 || t.size() != 3) {
    why = "expected time yyyy/mm/dd hh:mm:ss.sss";
    return std::nullopt;
  }
  const auto y = parseInt(d[0]), mo = parseInt(d[1]), dd = parseInt(d[2]), h = parseInt(t[0]), mi = parseInt(t[1]);
  const auto s = parseDouble(t[2]);
  if (!y || !mo || !dd || !h || !mi || !s) {
    why = "expected time yyyy/mm/dd hh:mm:ss.sss";
    return std::nullopt;
  }
  CalendarTime c;
  c.year = static_cast<int>(*y < 100 && *y >= 0 ? *y + (*y < 80 ? 2000 : 1900) : *y);  // RTKLIB's 2-digit years
  if (*y > 2200 || c.year < 1980 || *mo < 1 || *mo > 12 || *dd < 1 || *dd > 31 || *h < 0 || *h > 23 || *mi < 0 ||
      *mi > 59 || *s < 0.0 || *s >= 61.0) {
    why = fmt::format("time {} {} out of range", date, tod);
    return std::nullopt;
  }
  c.month = static_cast<int>(*mo);
  c.day = static_cast<int>(*dd);
  c.hour = static_cast<int>(*h);
  c.minute = static_cast<int>(*mi);
  c.second = *s;
  switch (scale) {
    case TimeScale::Gpst: return GpsTime::fromCalendar(c);
    case TimeScale::Utc: return GpsTime::fromUtc(c);
    case TimeScale::Jst: return GpsTime::fromUtc(c) - 9.0 * 3600.0;
  }
  return std::nullopt;
}

// d m s in three tokens; the sign sits on the degrees, which may be "-0".
double dmsToDeg(std::string_view d_tok, double d, double m, double s) {
  const double v = std::abs(d) + m / 60.0 + s / 3600.0;
  return trim(d_tok).starts_with('-') ? -v : v;
}

// Fills `e` from one data row; returns the reason if the row is damaged.
std::string parseRow(std::string_view text, const PosOptions& o, SolutionEpoch& e) {
  const auto tok = splitTokens(text);
  if (tok.size() < 2) return "expected time and position fields";
  std::string why;
  std::size_t i = 0;
  if (tok[0].find('/') != std::string_view::npos) {
    const auto t = parseCalendar(tok[0], tok[1], o.scale, why);
    if (!t) return why;
    e.time = *t;
  } else {
    const auto w = parseDouble(tok[0]), s = parseDouble(tok[1]);
    if (!w || !s) return "expected time yyyy/mm/dd hh:mm:ss.sss or week tow";
    if (why = checkWeekTow(*w, *s); !why.empty()) return why;
    e.time = GpsTime::fromWeekTow(static_cast<int>(*w), *s);
    if (o.scale == TimeScale::Utc) e.time = e.time + static_cast<double>(leapSecondsAtGps(e.time));
  }
  i = 2;
  std::vector<double> v;
  for (std::size_t k = i; k < tok.size(); ++k) {
    const auto x = parseDouble(tok[k]);
    if (!x) return fmt::format("field {} ('{}') is not a number", k + 1, tok[k]);
    v.push_back(*x);
  }
  const std::size_t npos = o.layout == PosLayout::LlhDms ? 7 : 3;
  if (v.size() < npos) return fmt::format("expected {} position fields after the time, found {}", npos, v.size());

  Geodetic g;
  if (o.layout == PosLayout::Xyz) {
    e.pos = {v[0], v[1], v[2]};
    if (why = checkEcef(e.pos); !why.empty()) return why;
    g = ecefToGeodetic(e.pos);
  } else {
    double lat = v[0], lon = v[1], h = v[2];
    if (o.layout == PosLayout::LlhDms) {
      lat = dmsToDeg(tok[2], v[0], v[1], v[2]);
      lon = dmsToDeg(tok[5], v[3], v[4], v[5]);
      h = v[6];
    }
    if (why = checkLatLonH(lat, lon, h); !why.empty()) return why;
    g = {lat * kDeg, lon * kDeg, h};
    e.pos = geodeticToEcef(g);
  }

  std::size_t k = npos;
  e.quality = Quality::Single;  // a position without a Q column claims nothing more
  if (k < v.size()) {
    if (!isIntegral(v[k], 0, 7)) return fmt::format("Q {} is not 0..7", v[k]);
    e.quality = static_cast<Quality>(static_cast<int>(v[k++]));
  }
  if (k < v.size()) {
    if (!isIntegral(v[k], 0, 999)) return fmt::format("ns {} is not a satellite count", v[k]);
    e.num_sats = static_cast<int>(v[k++]);
  }
  if (k + 3 <= v.size()) {
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    // .pos order: xyz: sdx sdy sdz sdxy sdyz sdzx; llh: sdn sde sdu sdne sdeu sdun (ENU indices).
    const bool xyz = o.layout == PosLayout::Xyz;
    const int d0 = xyz ? 0 : 1, d1 = xyz ? 1 : 0;
    c(d0, d0) = v[k] * v[k];
    c(d1, d1) = v[k + 1] * v[k + 1];
    c(2, 2) = v[k + 2] * v[k + 2];
    k += 3;
    if (k + 3 <= v.size()) {
      c(0, 1) = c(1, 0) = signedSquare(v[k]);
      if (xyz) {
        c(1, 2) = c(2, 1) = signedSquare(v[k + 1]);
        c(0, 2) = c(2, 0) = signedSquare(v[k + 2]);
      } else {
        c(0, 2) = c(2, 0) = signedSquare(v[k + 1]);
        c(1, 2) = c(2, 1) = signedSquare(v[k + 2]);
      }
      k += 3;
    }
    e.pos_cov = xyz ? c : covEnuToEcef(c, g.lat, g.lon);
  }
  if (k < v.size()) e.age_s = v[k++];
  if (k < v.size()) e.ratio = v[k++];
  if (k + 3 <= v.size()) {
    if (o.layout == PosLayout::Xyz) e.vel = {v[k], v[k + 1], v[k + 2]};
    else e.vel = rotEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(v[k + 1], v[k], v[k + 2]);  // vn ve vu
    e.has_velocity = true;
  }
  return {};
}

}  // namespace

std::vector<SolutionEpoch> readRtklibPos(const std::vector<TextLine>& lines, const std::string& name,
                                         Diagnostics& diag) {
  PosOptions opt;
  RowTally tally(name, diag);
  std::vector<SolutionEpoch> out;
  for (const auto& l : lines) {
    const std::string_view s = trim(l.text);
    if (s.empty()) continue;
    if (s.front() == '%') {
      readHeaderLine(s, opt, name, l.number);
      continue;
    }
    if (s.front() == '#' || s.front() == ';') continue;  // comments, as pos2kml reads them
    SolutionEpoch e;
    if (const std::string why = parseRow(s, opt, e); !why.empty()) {
      tally.bad(l.number, why);
      continue;
    }
    tally.good();
    out.push_back(e);
  }
  tally.finish(lines.empty() ? 0 : lines.back().number);
  return out;
}

}  // namespace canyon::detail
