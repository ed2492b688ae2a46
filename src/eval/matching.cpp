#include "eval/matching.h"

#include <stdexcept>

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "common/geodesy.h"

namespace canyon {
namespace {

int64_t toNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

// floor(a / b) and ceil(a / b) for b > 0, also for negative a.
int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && (a < 0)); }
int64_t ceilDiv(int64_t a, int64_t b) { return a / b + ((a % b != 0) && (a > 0)); }

struct Interval {
  int64_t a, b;  // ns, closed
};

// Where truthAt() gives a position: runs of truth epochs no more than max_gap apart, widened by
// the exact tolerance at both ends.
std::vector<Interval> truthCoverage(const std::vector<SolutionEpoch>& truth, const MatchOptions& opt) {
  const int64_t tol = toNs(opt.exact_tol_s), gap = toNs(opt.max_gap_s);
  std::vector<Interval> cov;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int64_t t = truth[i].time.ns;
    if (i == 0 || t - truth[i - 1].time.ns > gap) cov.push_back({t - tol, t + tol});
    else cov.back().b = t + tol;
  }
  return cov;
}

Eigen::Vector3d enuError(const Eigen::Vector3d& sol, const Eigen::Vector3d& truth) {
  const Geodetic g = ecefToGeodetic(truth);
  return rotEcefToEnu(g.lat, g.lon) * (sol - truth);
}

// Span, nominal interval and the epoch grid over the span; the fields of MatchResult that depend
// only on the solution's times.
struct Grid {
  int64_t t0 = 0, t1 = 0;             // first and last solution epoch, ns
  int64_t dt = 0, count = 0;          // grid t0 + k dt, k < count
};

Grid solutionGrid(const std::vector<SolutionEpoch>& solution) {
  Grid g;
  if (solution.empty()) return g;
  std::vector<int64_t> t;
  t.reserve(solution.size());
  for (const auto& e : solution) t.push_back(e.time.ns);
  std::sort(t.begin(), t.end());
  std::vector<int64_t> d;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) d.push_back(t[i] - t[i - 1]);
  g.t0 = t.front();
  g.t1 = t.back();
  g.count = 1;
  if (d.empty()) return g;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  g.dt = d[d.size() / 2];
  g.count = (t.back() - t.front() + g.dt / 2) / g.dt + 1;
  return g;
}

std::size_t gridPointsIn(const Grid& g, const std::vector<Interval>& cov) {
  if (g.count == 0) return 0;
  if (g.dt == 0) {
    for (const auto& c : cov)
      if (g.t0 >= c.a && g.t0 <= c.b) return 1;
    return 0;
  }
  int64_t n = 0;
  for (const auto& c : cov) {
    const int64_t k0 = std::max<int64_t>(0, ceilDiv(c.a - g.t0, g.dt));
    const int64_t k1 = std::min<int64_t>(g.count - 1, floorDiv(c.b - g.t0, g.dt));
    if (k1 >= k0) n += k1 - k0 + 1;
  }
  return static_cast<std::size_t>(n);
}

void fillSpan(const std::vector<SolutionEpoch>& solution, const Grid& g, MatchResult& r) {
  r.solution_epochs = solution.size();
  r.nominal_interval_s = static_cast<double>(g.dt) * 1e-9;
}

}  // namespace

std::optional<Eigen::Vector3d> truthAt(const std::vector<SolutionEpoch>& truth, GpsTime t, const MatchOptions& opt,
                                       bool* interpolated) {
  if (interpolated) *interpolated = false;
  if (truth.empty()) return std::nullopt;
  const auto after = std::lower_bound(truth.begin(), truth.end(), t,
                                      [](const SolutionEpoch& e, GpsTime x) { return e.time < x; });
  const int64_t tol = toNs(opt.exact_tol_s);
  // The nearest epoch within the tolerance is used as it is.
  const SolutionEpoch* nearest = nullptr;
  int64_t best = tol;
  if (after != truth.end() && after->time.ns - t.ns <= best) {
    nearest = &*after;
    best = after->time.ns - t.ns;
  }
  if (after != truth.begin() && t.ns - std::prev(after)->time.ns <= best) nearest = &*std::prev(after);
  if (nearest) return nearest->pos;
  if (after == truth.end() || after == truth.begin()) return std::nullopt;
  const SolutionEpoch& b = *std::prev(after);
  const SolutionEpoch& a = *after;
  const int64_t span = a.time.ns - b.time.ns;
  if (span <= 0 || span > toNs(opt.max_gap_s)) return std::nullopt;
  const double w = static_cast<double>(t.ns - b.time.ns) / static_cast<double>(span);
  if (interpolated) *interpolated = true;
  return b.pos + w * (a.pos - b.pos);
}

MatchResult matchToTruth(const std::vector<SolutionEpoch>& solution, std::vector<SolutionEpoch> truth,
                         const MatchOptions& opt) {
  std::stable_sort(truth.begin(), truth.end(),
                   [](const SolutionEpoch& x, const SolutionEpoch& y) { return x.time < y.time; });
  MatchResult r;
  const Grid g = solutionGrid(solution);
  fillSpan(solution, g, r);
  for (const auto& e : solution) {
    if (e.quality == Quality::None) {
      ++r.no_solution;
      continue;
    }
    bool interp = false;
    const auto p = truthAt(truth, e.time, opt, &interp);
    if (!p) {
      ++r.unmatched;
      continue;
    }
    r.errors.push_back({e.time, e.quality, enuError(e.pos, *p), interp, enuCovariance(e)});
  }
  if (!solution.empty()) {
    const int64_t tol = toNs(opt.exact_tol_s);
    r.truth_epochs_in_span = static_cast<std::size_t>(std::count_if(truth.begin(), truth.end(), [&](const auto& t) {
      return t.time.ns >= g.t0 - tol && t.time.ns <= g.t1 + tol;
    }));
    r.expected_epochs = gridPointsIn(g, truthCoverage(truth, opt));
  }
  return r;
}

MatchResult matchToPoint(const std::vector<SolutionEpoch>& solution, const Eigen::Vector3d& truth_ecef) {
  MatchResult r;
  const Grid g = solutionGrid(solution);
  fillSpan(solution, g, r);
  r.expected_epochs = static_cast<std::size_t>(g.count);
  for (const auto& e : solution) {
    if (e.quality == Quality::None) {
      ++r.no_solution;
      continue;
    }
    r.errors.push_back({e.time, e.quality, enuError(e.pos, truth_ecef), false, enuCovariance(e)});
  }
  return r;
}

Eigen::Vector3d parseTruthPoint(const std::string& text) {
  double v[3] = {0, 0, 0};
  std::string_view s = text;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = s.find(',');
    if ((i < 2) != (comma != std::string_view::npos))
      throw UsageError(fmt::format("--truth-point '{}': expected LAT,LON,H", text));
    std::string_view f = s.substr(0, comma);
    while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
    while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
    if (!f.empty() && f.front() == '+') f.remove_prefix(1);
    const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v[i]);
    if (f.empty() || ec != std::errc() || p != f.data() + f.size() || !std::isfinite(v[i]))
      throw UsageError(fmt::format("--truth-point '{}': '{}' is not a number", text, f));
    if (comma != std::string_view::npos) s.remove_prefix(comma + 1);
  }
  if (std::abs(v[0]) > 90.0 || std::abs(v[1]) > 360.0 || std::abs(v[2]) > 1e7)
    throw UsageError(fmt::format("--truth-point '{}': latitude, longitude or height out of range", text));
  return geodeticToEcef({v[0] * kDeg, v[1] * kDeg, v[2]});
}

void moveTruthToLeverArm(std::vector<SolutionEpoch>& truth, const Eigen::Vector3d& lever_b) {
  for (auto& t : truth) {
    if (!t.has_attitude) throw std::invalid_argument("the truth has no attitude, so a lever arm cannot be applied");
    const Geodetic g = ecefToGeodetic(t.pos);
    t.pos += rotEcefToEnu(g.lat, g.lon).transpose() * (t.q_enu_body * lever_b);
  }
}

}  // namespace canyon
