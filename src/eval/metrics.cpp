#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace canyon {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t a, std::size_t b) {
  return b == 0 ? kNaN : static_cast<double>(a) / static_cast<double>(b);
}

// Capped at 1 (a solution denser than its nominal rate in places); NaN stays NaN.
double capAtOne(double x) { return x > 1.0 ? 1.0 : x; }

// NEES of each epoch whose covariance is positive definite (see metrics.h).
void consistency(const std::vector<const EpochError*>& epochs, GroupMetrics& g) {
  std::vector<double> nees;
  for (const EpochError* e : epochs) {
    const Eigen::LLT<Eigen::Matrix3d> llt(e->cov_enu);
    if (llt.info() != Eigen::Success || !e->cov_enu.allFinite()) continue;
    nees.push_back(e->enu.dot(llt.solve(e->enu)));
  }
  g.covariance_epochs = nees.size();
  const auto inside = std::count_if(nees.begin(), nees.end(), [](double x) { return x <= kNees3Sigma; });
  g.inside_3sigma = ratio(static_cast<std::size_t>(inside), nees.size());
  g.median_nees = percentile(std::move(nees), 50);
}

}  // namespace

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

ErrorStats errorStats(const std::vector<Eigen::Vector3d>& enu) {
  ErrorStats s;
  s.epochs = enu.size();
  if (enu.empty()) {
    s.rms_e = s.rms_n = s.rms_u = s.rms_h = s.rms_3d = kNaN;
    s.mean_e = s.mean_n = s.mean_u = kNaN;
    s.p50_h = s.p68_h = s.p95_h = s.p50_3d = s.p68_3d = s.p95_3d = s.max_3d = kNaN;
    return s;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  std::vector<double> h, d3;
  h.reserve(enu.size());
  d3.reserve(enu.size());
  for (const auto& e : enu) {
    sum += e;
    sq += e.cwiseProduct(e);
    h.push_back(std::hypot(e.x(), e.y()));
    d3.push_back(e.norm());
  }
  const double n = static_cast<double>(enu.size());
  s.mean_e = sum.x() / n;
  s.mean_n = sum.y() / n;
  s.mean_u = sum.z() / n;
  s.rms_e = std::sqrt(sq.x() / n);
  s.rms_n = std::sqrt(sq.y() / n);
  s.rms_u = std::sqrt(sq.z() / n);
  s.rms_h = std::sqrt((sq.x() + sq.y()) / n);
  s.rms_3d = std::sqrt(sq.sum() / n);
  s.max_3d = *std::max_element(d3.begin(), d3.end());
  s.p50_h = percentile(h, 50);
  s.p68_h = percentile(h, 68);
  s.p95_h = percentile(h, 95);
  s.p50_3d = percentile(d3, 50);
  s.p68_3d = percentile(d3, 68);
  s.p95_3d = percentile(std::move(d3), 95);
  return s;
}

EvalMetrics computeMetrics(const MatchResult& m, double threshold) {
  EvalMetrics r;
  r.match = m;
  r.match.errors.clear();
  r.wrong_fix_threshold_m = threshold;
  std::vector<Eigen::Vector3d> all, fixed;
  std::vector<const EpochError*> all_epochs, fixed_epochs;
  all.reserve(m.errors.size());
  for (const auto& e : m.errors) {
    all.push_back(e.enu);
    all_epochs.push_back(&e);
    if (e.quality != Quality::Fixed) continue;
    fixed.push_back(e.enu);
    fixed_epochs.push_back(&e);
    if (e.enu.norm() > threshold) ++r.wrong_fixes;
  }
  r.fixed_epochs = fixed.size();
  const double wrong = ratio(r.wrong_fixes, r.fixed_epochs);
  r.all = {all.size(), capAtOne(ratio(all.size(), m.expected_epochs)), ratio(fixed.size(), all.size()), wrong,
           errorStats(all)};
  r.fixed = {fixed.size(), capAtOne(ratio(fixed.size(), m.expected_epochs)), fixed.empty() ? kNaN : 1.0, wrong,
             errorStats(fixed)};
  consistency(all_epochs, r.all);
  consistency(fixed_epochs, r.fixed);
  return r;
}

}  // namespace canyon
