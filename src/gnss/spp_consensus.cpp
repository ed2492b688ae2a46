// MSAC consensus start for the robust SPP fit (see consensusWeights in spp_wls.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gnss/spp_wls.h"

namespace canyon::gnss {
namespace {

constexpr size_t kMinTrials = 20;  // random draws before the adaptive stop may apply

// Binomial coefficient, saturating at `cap`.
double choose(size_t n, size_t k, double cap) {
  double c = 1.0;
  for (size_t i = 1; i <= k; ++i) {
    c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
    if (c > cap) return cap + 1.0;
  }
  return c;
}

// Next k-combination of {0..n-1} in lexicographic order; false after the last.
bool nextCombination(std::vector<size_t>& idx, size_t n) {
  const size_t k = idx.size();
  for (size_t i = k; i-- > 0;) {
    if (idx[i] < n - k + i) {
      ++idx[i];
      for (size_t j = i + 1; j < k; ++j) idx[j] = idx[j - 1] + 1;
      return true;
    }
  }
  return false;
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<double> consensusWeights(const std::vector<RangeMeasurement>& meas,
                                     const std::vector<char>& active, const Eigen::Vector3d& start,
                                     const WlsOptions& opt, Eigen::Vector3d* pos,
                                     const ClockPrior* prior) {
  const size_t n = meas.size();
  std::vector<size_t> act;
  std::array<bool, kNumSystems> present{};
  for (size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    act.push_back(i);
    present[static_cast<size_t>(clockSystemIndex(meas[i].sat.sys))] = true;
  }
  const size_t nsys = static_cast<size_t>(std::count(present.begin(), present.end(), true));
  const size_t k = 4 + nsys;
  if (act.size() <= k) return {};  // no redundancy outside a subset: nothing to vote

  const auto trials = static_cast<size_t>(std::max(opt.consensus_trials, 1));
  const bool enumerate = choose(act.size(), k, static_cast<double>(trials)) <= static_cast<double>(trials);
  std::mt19937 rng(12345u + static_cast<unsigned>(act.size()));
  std::vector<size_t> comb(k);
  for (size_t i = 0; i < k; ++i) comb[i] = i;

  const double c2 = opt.consensus_threshold * opt.consensus_threshold;
  const double neg = std::max(opt.robust_negative_factor, 1e-3);  // negative residuals: wider
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_u;
  Eigen::Vector3d best_pos = start;
  std::vector<double> w(n, 0.0);
  size_t needed_trials = trials;
  for (size_t t = 0; t < trials; ++t) {
    std::fill(w.begin(), w.end(), 0.0);
    if (enumerate) {
      if (t > 0 && !nextCombination(comb, act.size())) break;
      for (size_t i : comb) w[act[i]] = 1.0;
    } else {
      std::vector<size_t> pool = act;
      for (size_t i = 0; i < k; ++i) {
        std::uniform_int_distribution<size_t> pick(i, pool.size() - 1);
        std::swap(pool[i], pool[pick(rng)]);
        w[pool[i]] = 1.0;
      }
    }
    const RangeFit f = fitRanges(meas, w, start, opt.max_iterations, 1e-3, prior);
    if (!f.ok) continue;
    // Clocks of systems absent from the subset: median of their residuals.
    std::array<double, kNumSystems> extra{};
    for (size_t s = 0; s < static_cast<size_t>(kNumSystems); ++s) {
      if (!present[s] || f.clock_valid[s]) continue;
      std::vector<double> r;
      for (size_t i : act)
        if (static_cast<size_t>(clockSystemIndex(meas[i].sat.sys)) == s) r.push_back(f.residual_m[i]);
      extra[s] = median(r);
    }
    double cost = 0.0;
    std::vector<double> u(n, std::numeric_limits<double>::infinity());
    for (size_t i : act) {
      const auto s = static_cast<size_t>(clockSystemIndex(meas[i].sat.sys));
      const double v = f.residual_m[i] - extra[s];
      u[i] = v / std::sqrt(varianceFor(meas[i], v));
      cost += std::min(u[i] * u[i], u[i] < 0.0 ? neg * neg * c2 : c2);
      if (cost >= best_cost) break;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_u = std::move(u);
      best_pos = f.pos;
      // Adaptive number of random trials (Fischler and Bolles 1981): enough that a subset of
      // inliers only has been drawn with probability 0.999 at the best inlier ratio so far.
      size_t inliers = 0;
      for (size_t i : act) inliers += std::abs(best_u[i]) <= opt.consensus_threshold ? 1 : 0;
      const double ratio = static_cast<double>(inliers) / static_cast<double>(act.size());
      const double p_good = std::pow(ratio, static_cast<double>(k));
      if (!enumerate && p_good > 0.0) {
        const double needed = p_good >= 1.0 ? 1.0 : std::log(1e-3) / std::log(1.0 - p_good);
        needed_trials = std::min(needed_trials, static_cast<size_t>(std::ceil(needed)) + 1);
      }
    }
    if (t + 1 >= std::max(needed_trials, kMinTrials)) break;
  }
  if (best_u.empty()) return {};
  std::vector<double> out(n, 0.0);
  for (size_t i : act)
    out[i] = (best_u[i] < 0.0 ? -best_u[i] / neg : best_u[i]) <= opt.consensus_threshold ? 1.0 : 0.0;
  if (pos) *pos = best_pos;
  return out;
}

}  // namespace canyon::gnss
