// The generic fault detection and exclusion loop (RAIM FDE). The chi-square quantile is the
// one of common/statistics.h (shared with the fixed-solution validation).
#include <cmath>
#include <limits>
#include <map>

#include "common/statistics.h"
#include "gnss/ambiguity_resolution.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss {

namespace {

// Wilson-Hilferty normal score of a chi-square statistic: a monotone stand-in for the p-value
// that does not underflow for grossly failing subsets, so that they can still be ranked.
double chiSquareScore(double x, int dof) {
  const double k = dof, v = 2.0 / (9.0 * k);
  return (std::cbrt(std::max(x, 0.0) / k) - (1.0 - v)) / std::sqrt(v);
}

}  // namespace

FdeOutcome faultDetectionExclusion(std::vector<char> active, const SubsetFitFn& fit, double pfa,
                                   int max_exclusions) {
  std::map<int, double> thresholds;
  auto threshold = [&](int dof) {
    auto it = thresholds.find(dof);
    if (it == thresholds.end()) it = thresholds.emplace(dof, chiSquareQuantile(1.0 - pfa, dof)).first;
    return it->second;
  };
  FdeOutcome out;
  SubsetFitStats stats = fit(active);
  while (stats.ok && stats.dof >= 1 && stats.sse > threshold(stats.dof) &&
         out.exclusions < max_exclusions) {
    int best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    SubsetFitStats best_stats;
    for (size_t i = 0; i < active.size(); ++i) {
      if (!active[i]) continue;
      active[i] = 0;
      const SubsetFitStats s = fit(active);
      active[i] = 1;
      if (!s.ok || s.dof < 1) continue;
      const double score = chiSquareScore(s.sse, s.dof);
      if (score < best_score) {
        best_score = score;
        best = static_cast<int>(i);
        best_stats = s;
      }
    }
    if (best < 0) break;
    active[static_cast<size_t>(best)] = 0;
    stats = best_stats;
    ++out.exclusions;
  }
  out.active = std::move(active);
  out.stats = stats;
  out.threshold = stats.dof >= 1 ? threshold(stats.dof) : 0.0;
  out.consistent = stats.ok && stats.dof >= 1 && stats.sse <= out.threshold;
  return out;
}

}  // namespace canyon::gnss
