#include "gnss/ambiguity_resolution.h"

#include "common/statistics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Dense>

namespace canyon::gnss {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd select(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[idx[i]];
  return out;
}

Eigen::MatrixXd select(const Eigen::MatrixXd& Q, const std::vector<int>& r,
                       const std::vector<int>& c) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(c.size()));
  for (size_t i = 0; i < r.size(); ++i)
    for (size_t j = 0; j < c.size(); ++j)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = Q(r[i], c[j]);
  return out;
}

/// Ratio threshold for a subset: the constant, or the fixed-failure-rate one.
double thresholdFor(const Eigen::MatrixXd& Q, const ParOptions& opt) {
  if (opt.ffrt_failure_rate <= 0.0) return opt.ratio_threshold;
  FfRatioOptions ff;
  ff.failure_rate = opt.ffrt_failure_rate;
  ff.samples = opt.ffrt_samples;
  const FfRatio r = fixedFailureRateThreshold(Q, ff);
  return r.ok ? r.threshold : kInf;
}

}  // namespace

double ratioStatistic(const LambdaResult& r) {
  if (r.sq_norms.size() < 2) return 0.0;
  if (r.sq_norms[0] <= 0.0) return r.sq_norms[1] > 0.0 ? kInf : 0.0;
  return r.sq_norms[1] / r.sq_norms[0];
}

double bootstrapSuccessRate(const Eigen::VectorXd& D) {
  if (D.size() == 0 || !D.allFinite()) return 0.0;
  double log_p = 0.0;  // sum of logs: a product of many factors near 1 stays accurate
  for (Eigen::Index i = 0; i < D.size(); ++i) {
    if (!(D[i] > 0.0)) return 0.0;
    const double f = std::erf(1.0 / (2.0 * std::sqrt(2.0 * D[i])));  // 2 Phi(1/(2 sigma)) - 1
    if (f <= 0.0) return 0.0;
    log_p += std::log(f);
  }
  return std::exp(log_p);
}

double bootstrapSuccessRate(const Eigen::MatrixXd& Q) {
  const Decorrelation d = decorrelate(Q);
  return d.ok ? bootstrapSuccessRate(d.D) : 0.0;
}

FfRatio fixedFailureRateThreshold(const Eigen::MatrixXd& Q, const FfRatioOptions& opt) {
  FfRatio out;
  const Decorrelation dec = decorrelate(0.5 * (Q + Q.transpose()));
  if (!dec.ok || opt.samples < 1) return out;
  // Draw in the decorrelated space: zhat = L^T diag(sqrt(D)) g has covariance L^T D L = Q_z,
  // and the true integer is 0.
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> gauss;
  const Eigen::ArrayXd sd = dec.D.array().sqrt();
  const auto n = dec.D.size();
  std::vector<double> failed_ratios;
  Eigen::VectorXd g(n);
  Eigen::MatrixXd cand;
  Eigen::VectorXd norms;
  for (int s = 0; s < opt.samples; ++s) {
    for (Eigen::Index i = 0; i < n; ++i) g[i] = gauss(rng) * sd[i];
    const Eigen::VectorXd zhat = dec.L.transpose() * g;
    if (mlambdaSearch(zhat, dec.L, dec.D, 2, 1'000'000, cand, norms) != LambdaStatus::kOk) {
      failed_ratios.push_back(kInf);  // count an unfinished search as a failure
      continue;
    }
    if (!cand.col(0).isZero(0)) failed_ratios.push_back(norms[0] > 0 ? norms[1] / norms[0] : kInf);
  }
  out.ils_failure = static_cast<double>(failed_ratios.size()) / opt.samples;
  const auto allowed = static_cast<size_t>(std::floor(opt.failure_rate * opt.samples));
  if (failed_ratios.size() <= allowed) {
    out.threshold = 1.0;
  } else {
    // Accept only ratios above the (allowed+1)-th largest failing ratio.
    std::sort(failed_ratios.begin(), failed_ratios.end(), std::greater<>());
    const double r = failed_ratios[allowed];
    out.threshold = std::clamp(std::nextafter(r, kInf), 1.0, opt.max_threshold);
  }
  out.ok = true;
  return out;
}

double ambiguityDoubtScore(double var, const AmbiguityInfo& info, const ParOptions& opt) {
  const double s_ref = std::sin(opt.ref_elevation_rad);
  const double s_el = std::max(std::sin(info.elevation_rad), 1e-3);
  const double el_factor = std::max(1.0, (s_ref * s_ref) / (s_el * s_el));
  const double arc_factor =
      std::max(1.0, static_cast<double>(opt.ref_arc_epochs) / std::max(info.arc_epochs, 1));
  return var * el_factor * arc_factor;
}

ParResult resolvePartial(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                         const std::vector<AmbiguityInfo>& info, const ParOptions& opt) {
  ParResult res;
  const int n = static_cast<int>(a.size());
  if (n == 0 || Q.rows() != n || Q.cols() != n || (!info.empty() && static_cast<int>(info.size()) != n))
    return res;
  const AmbiguityInfo kDefault;
  auto infoOf = [&](int i) -> const AmbiguityInfo& {
    return info.empty() ? kDefault : info[static_cast<size_t>(i)];
  };

  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(a[i]) && std::isfinite(Q(i, i)) && Q(i, i) > 0.0) active.push_back(i);
    else res.dropped.push_back(i);
  }
  // kScore: most doubtful first; ties by index so that the order is deterministic.
  std::vector<int> drop_order = active;
  std::vector<double> score(static_cast<size_t>(n), 0.0);
  for (int i : active) score[static_cast<size_t>(i)] = ambiguityDoubtScore(Q(i, i), infoOf(i), opt);
  std::stable_sort(drop_order.begin(), drop_order.end(), [&](int x, int y) {
    return score[static_cast<size_t>(x)] > score[static_cast<size_t>(y)];
  });
  size_t next_drop = 0;

  const int min_n = std::max(opt.min_ambiguities, 1);
  while (static_cast<int>(active.size()) >= min_n) {
    const Eigen::VectorXd as = select(a, active);
    const Eigen::MatrixXd Qs = select(Q, active, active);
    const LambdaResult lr = lambdaSearch(as, Qs, 2, opt.max_nodes);
    res.subset = active;
    res.status = lr.status;
    res.success_rate = lr.ok ? bootstrapSuccessRate(lr.D) : 0.0;
    res.ratio = lr.ok ? ratioStatistic(lr) : 0.0;
    res.ratio_threshold = (lr.ok && res.success_rate >= opt.min_success_rate) ? thresholdFor(Qs, opt)
                                                                              : opt.ratio_threshold;
    if (lr.ok && res.success_rate >= opt.min_success_rate && res.ratio >= res.ratio_threshold) {
      res.fixed = true;
      res.fixed_amb = lr.candidates.col(0);
      return res;
    }
    if (static_cast<int>(active.size()) == min_n) break;
    int victim = -1;
    if (opt.order == DropOrder::kScore) {
      while (next_drop < drop_order.size() &&
             std::find(active.begin(), active.end(), drop_order[next_drop]) == active.end())
        ++next_drop;
      victim = drop_order[next_drop++];
    } else {  // greedy: the removal that leaves the highest bootstrapped success rate
      double best = -1.0;
      for (int cand : active) {
        std::vector<int> rest;
        for (int i : active)
          if (i != cand) rest.push_back(i);
        const double p = bootstrapSuccessRate(select(Q, rest, rest));
        if (p > best) {
          best = p;
          victim = cand;
        }
      }
    }
    active.erase(std::find(active.begin(), active.end(), victim));
    res.dropped.push_back(victim);
  }
  return res;
}

bool conditionOnFixed(const Eigen::VectorXd& x, const Eigen::MatrixXd& Q,
                      const std::vector<int>& fixed_idx, const Eigen::VectorXd& values,
                      std::vector<int>& rest_idx, Eigen::VectorXd& x_rest,
                      Eigen::MatrixXd& Q_rest) {
  const int n = static_cast<int>(x.size());
  rest_idx.clear();
  std::vector<bool> is_fixed(static_cast<size_t>(n), false);
  for (int i : fixed_idx) {
    if (i < 0 || i >= n) return false;
    is_fixed[static_cast<size_t>(i)] = true;
  }
  for (int i = 0; i < n; ++i)
    if (!is_fixed[static_cast<size_t>(i)]) rest_idx.push_back(i);
  x_rest = select(x, rest_idx);
  Q_rest = select(Q, rest_idx, rest_idx);
  if (fixed_idx.empty()) return true;
  if (values.size() != static_cast<Eigen::Index>(fixed_idx.size())) return false;
  const Eigen::MatrixXd Qff = select(Q, fixed_idx, fixed_idx);
  const Eigen::MatrixXd Qrf = select(Q, rest_idx, fixed_idx);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Qff);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      ldlt.vectorD().minCoeff() <= 1e-14 * ldlt.vectorD().maxCoeff())
    return false;
  // x_r|f = x_r - Q_rf Q_ff^-1 (x_f - z_f),  Q_r|f = Q_rr - Q_rf Q_ff^-1 Q_fr
  x_rest -= Qrf * ldlt.solve(select(x, fixed_idx) - values);
  Q_rest -= Qrf * ldlt.solve(Qrf.transpose());
  Q_rest = 0.5 * (Q_rest + Q_rest.transpose());
  return true;
}

WideLaneFirstResult resolveWideLaneFirst(const Eigen::VectorXd& n1, const Eigen::VectorXd& n2,
                                         const Eigen::MatrixXd& Q,
                                         const std::vector<AmbiguityInfo>& info,
                                         const WideLaneFirstOptions& opt) {
  WideLaneFirstResult out;
  const auto n = n1.size();
  if (n == 0 || n2.size() != n || Q.rows() != 2 * n || Q.cols() != 2 * n) return out;
  // [N_w; N1] = T [N1; N2],  T = [[I, -I], [I, 0]]
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  T.topLeftCorner(n, n).setIdentity();
  T.topRightCorner(n, n) = -Eigen::MatrixXd::Identity(n, n);
  T.bottomLeftCorner(n, n).setIdentity();
  Eigen::VectorXd x(2 * n);
  x << n1 - n2, n1;
  const Eigen::MatrixXd Qx = T * Q * T.transpose();
  out.wl_float = x.head(n);
  out.Q_wl = Qx.topLeftCorner(n, n);

  std::vector<AmbiguityInfo> wl_info = info;
  for (auto& i : wl_info) i.wide_lane = true;
  out.wide_lane = resolvePartial(out.wl_float, out.Q_wl, wl_info, opt.wide_lane);

  std::vector<int> rest;
  Eigen::VectorXd xr;
  Eigen::MatrixXd Qr;
  const std::vector<int> fixed = out.wide_lane.fixed ? out.wide_lane.subset : std::vector<int>{};
  if (!conditionOnFixed(x, Qx, fixed, out.wide_lane.fixed_amb, rest, xr, Qr)) return out;
  // rest = the unfixed wide lanes followed by all n L1 entries (indices n..2n-1).
  out.l1_conditioned = xr.tail(n);
  out.Q_l1_conditioned = Qr.bottomRightCorner(n, n);
  out.l1 = resolvePartial(out.l1_conditioned, out.Q_l1_conditioned, info, opt.narrow_lane);
  if (!out.wide_lane.fixed || !out.l1.fixed) return out;
  std::vector<double> f1, f2;
  for (size_t k = 0; k < out.l1.subset.size(); ++k) {
    const int i = out.l1.subset[k];
    const auto& wl = out.wide_lane.subset;
    const auto it = std::find(wl.begin(), wl.end(), i);
    if (it == wl.end()) continue;
    const double nw = out.wide_lane.fixed_amb[it - wl.begin()];
    const double z1 = out.l1.fixed_amb[static_cast<Eigen::Index>(k)];
    out.both_fixed.push_back(i);
    f1.push_back(z1);
    f2.push_back(z1 - nw);
  }
  out.n1_fixed = Eigen::Map<Eigen::VectorXd>(f1.data(), static_cast<Eigen::Index>(f1.size()));
  out.n2_fixed = Eigen::Map<Eigen::VectorXd>(f2.data(), static_cast<Eigen::Index>(f2.size()));
  return out;
}

ResidualValidation validateFixedResiduals(const Eigen::VectorXd& residuals,
                                          const Eigen::VectorXd& sigmas,
                                          const ResidualValidationOptions& opt) {
  ResidualValidation v;
  const auto n = residuals.size();
  if (n == 0 || sigmas.size() != n || !residuals.allFinite() || !sigmas.allFinite() ||
      (sigmas.array() <= 0.0).any() || !(opt.alpha > 0.0 && opt.alpha < 1.0))
    return v;
  const Eigen::ArrayXd w = residuals.array() / sigmas.array();
  v.chi2 = w.square().sum();
  const int dof = opt.dof > 0 ? opt.dof : static_cast<int>(n);
  v.chi2_bound = chiSquareQuantile(1.0 - opt.alpha, dof);
  Eigen::Index worst = 0;
  v.max_normalized = w.abs().maxCoeff(&worst);
  v.worst = static_cast<int>(worst);
  v.local_bound = normalQuantile(1.0 - opt.alpha / (2.0 * static_cast<double>(n)));
  v.accepted = v.chi2 <= v.chi2_bound && v.max_normalized <= v.local_bound;
  return v;
}

}  // namespace canyon::gnss
