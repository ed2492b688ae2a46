// Gauss-Newton position fit, IGG-III robust re-weighting, DOPs and the combined core solve.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <fmt/format.h>

#include "common/statistics.h"
#include "gnss/ambiguity_resolution.h"
#include "gnss/atmosphere.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss {
namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();

int sysIdx(const RangeMeasurement& m) { return clockSystemIndex(m.sat.sys); }

bool usable(const RangeMeasurement& m) {
  return std::isfinite(m.pr_m) && std::isfinite(m.variance_m2) && m.variance_m2 > 0.0 &&
         m.sat_pos.allFinite();
}

}  // namespace

double varianceFor(const RangeMeasurement& m, double residual) {
  return residual < 0.0 && m.variance_neg_m2 > 0.0 ? m.variance_neg_m2 : m.variance_m2;
}

namespace {

// Design row and residual of measurement m at state (pos, clocks).
double rowAndResidual(const RangeMeasurement& m, const Eigen::Vector3d& pos, double clock,
                      Eigen::Vector3d& minus_u) {
  const Eigen::Vector3d d = m.sat_pos - pos;
  minus_u = -d / d.norm();
  return m.pr_m - (geometricRange(m.sat_pos, pos) + clock);
}

}  // namespace

bool ClockPrior::any() const {
  return std::count(valid.begin(), valid.end(), true) >= 2;
}

RangeFit fitRanges(const std::vector<RangeMeasurement>& meas, const std::vector<double>& weight,
                   const Eigen::Vector3d& start, int max_iterations, double convergence_m,
                   const ClockPrior* prior) {
  RangeFit f;
  const size_t n = meas.size();
  f.residual_m.assign(n, 0.0);
  f.clock_col.fill(-1);
  f.pos = start;
  std::vector<size_t> act;
  int np = 3;
  for (size_t i = 0; i < n; ++i) {
    if (i >= weight.size() || !(weight[i] > 0.0) || !usable(meas[i])) continue;
    act.push_back(i);
    int& col = f.clock_col[static_cast<size_t>(sysIdx(meas[i]))];
    if (col < 0) col = np++;
  }
  // Inter-system clock constraints: system pairs (ref, s) present with valid prior offsets.
  std::vector<std::pair<int, int>> cons;  // (column of ref, column of s)
  std::vector<double> cons_value;         // offset_s - offset_ref
  if (prior && prior->any() && prior->sigma_m > 0.0) {
    int ref = -1;
    for (size_t s = 0; s < static_cast<size_t>(kNumSystems); ++s) {
      if (f.clock_col[s] < 0 || !prior->valid[s]) continue;
      if (ref < 0) {
        ref = static_cast<int>(s);
        continue;
      }
      cons.emplace_back(f.clock_col[static_cast<size_t>(ref)], f.clock_col[s]);
      cons_value.push_back(prior->offset_m[s] - prior->offset_m[static_cast<size_t>(ref)]);
    }
  }
  f.num_active = static_cast<int>(act.size());
  f.num_constraints = static_cast<int>(cons.size());
  f.num_params = np;
  f.dof = f.num_active + f.num_constraints - np;
  if (f.dof < 0) {
    f.reason = f.num_constraints > 0
                   ? fmt::format("too few satellites: {} (+{} clock constraints) for {} unknowns",
                                 f.num_active, f.num_constraints, np)
                   : fmt::format("too few satellites: {} for {} unknowns", f.num_active, np);
    return f;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(np);
  x.head<3>() = start;
  const auto m = static_cast<Eigen::Index>(act.size());
  const auto mc = static_cast<Eigen::Index>(cons.size());
  Eigen::MatrixXd a(m + mc, np);
  Eigen::VectorXd b(m + mc);
  const double sw_cons = prior ? 1.0 / prior->sigma_m : 0.0;
  Eigen::MatrixXd normal;
  bool converged = false;
  std::vector<double> var(act.size(), 1.0);
  const int freeze_after = std::max(2, max_iterations / 2);
  for (int it = 0; it < max_iterations; ++it) {
    a.setZero();
    for (Eigen::Index r = 0; r < m; ++r) {
      const RangeMeasurement& mi = meas[act[static_cast<size_t>(r)]];
      const int col = f.clock_col[static_cast<size_t>(sysIdx(mi))];
      Eigen::Vector3d mu;
      const double v = rowAndResidual(mi, x.head<3>(), x(col), mu);
      // Two-sided variances follow the residual sign; the signs are frozen for the last
      // iterations so that a residual near zero cannot make the iteration oscillate.
      if (it < freeze_after) var[static_cast<size_t>(r)] = varianceFor(mi, v);
      const double sw = std::sqrt(weight[act[static_cast<size_t>(r)]] / var[static_cast<size_t>(r)]);
      a.block<1, 3>(r, 0) = sw * mu.transpose();
      a(r, col) = sw;
      b(r) = sw * v;
    }
    for (Eigen::Index r = 0; r < mc; ++r) {
      const auto [cr, cs] = cons[static_cast<size_t>(r)];
      a(m + r, cs) = sw_cons;
      a(m + r, cr) = -sw_cons;
      b(m + r) = sw_cons * (cons_value[static_cast<size_t>(r)] - (x(cs) - x(cr)));
    }
    normal = a.transpose() * a;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
        ldlt.vectorD().minCoeff() <= 1e-12 * ldlt.vectorD().maxCoeff()) {
      f.reason = "singular geometry";
      return f;
    }
    const Eigen::VectorXd dx = ldlt.solve(a.transpose() * b);
    if (!dx.allFinite()) {
      f.reason = "numerical failure";
      return f;
    }
    x += dx;
    f.iterations = it + 1;
    if (dx.norm() < convergence_m) {
      converged = true;
      break;
    }
  }
  f.pos = x.head<3>();
  if (!converged) {
    f.reason = fmt::format("no convergence in {} iterations", max_iterations);
    return f;
  }
  // Covariance at the final linearisation point.
  f.cov = normal.ldlt().solve(Eigen::MatrixXd::Identity(np, np));
  for (int s = 0; s < kNumSystems; ++s) {
    const int col = f.clock_col[static_cast<size_t>(s)];
    f.clock_valid[static_cast<size_t>(s)] = col >= 0;
    f.clock_m[static_cast<size_t>(s)] = col >= 0 ? x(col) : 0.0;
  }
  // Clock for the residuals of left-out measurements of a system without a column: from the
  // clock prior when it ties that system to one in the fit, else 0 (residual not meaningful).
  std::array<double, kNumSystems> clock_for = f.clock_m;
  if (prior && prior->any()) {
    int ref = -1;
    for (int s = 0; s < kNumSystems && ref < 0; ++s)
      if (f.clock_valid[static_cast<size_t>(s)] && prior->valid[static_cast<size_t>(s)]) ref = s;
    for (size_t s = 0; ref >= 0 && s < static_cast<size_t>(kNumSystems); ++s)
      if (!f.clock_valid[s] && prior->valid[s])
        clock_for[s] = f.clock_m[static_cast<size_t>(ref)] + prior->offset_m[s] -
                       prior->offset_m[static_cast<size_t>(ref)];
  }
  f.sse = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!usable(meas[i])) {
      f.residual_m[i] = kNaNd;
      continue;
    }
    Eigen::Vector3d mu;
    f.residual_m[i] =
        rowAndResidual(meas[i], f.pos, clock_for[static_cast<size_t>(sysIdx(meas[i]))], mu);
  }
  for (size_t i : act)
    f.sse += weight[i] * f.residual_m[i] * f.residual_m[i] / varianceFor(meas[i], f.residual_m[i]);
  for (size_t r = 0; r < cons.size(); ++r) {
    const double v = (cons_value[r] - (x(cons[r].second) - x(cons[r].first))) * sw_cons;
    f.sse += v * v;
  }
  f.ok = true;
  return f;
}

double iggWeight(double u, double k0, double k1) {
  const double au = std::abs(u);
  if (au <= k0) return 1.0;
  if (au > k1) return 0.0;
  const double t = (k1 - au) / (k1 - k0);
  return k0 / au * t * t;
}

std::optional<Dops> computeDops(const std::vector<AzEl>& azel, const std::vector<int>& group) {
  std::vector<int> groups;
  std::vector<int> count;
  for (size_t i = 0; i < azel.size(); ++i) {
    const int g = i < group.size() ? group[i] : 0;
    auto it = std::find(groups.begin(), groups.end(), g);
    if (it == groups.end()) {
      groups.push_back(g);
      count.push_back(1);
    } else {
      ++count[static_cast<size_t>(it - groups.begin())];
    }
  }
  const auto np = static_cast<Eigen::Index>(3 + groups.size());
  const auto n = static_cast<Eigen::Index>(azel.size());
  if (n < np) return std::nullopt;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, np);
  for (Eigen::Index r = 0; r < n; ++r) {
    const AzEl& ae = azel[static_cast<size_t>(r)];
    const int g = static_cast<size_t>(r) < group.size() ? group[static_cast<size_t>(r)] : 0;
    const auto col = 3 + (std::find(groups.begin(), groups.end(), g) - groups.begin());
    h(r, 0) = -std::cos(ae.el) * std::sin(ae.az);
    h(r, 1) = -std::cos(ae.el) * std::cos(ae.az);
    h(r, 2) = -std::sin(ae.el);
    h(r, col) = 1.0;
  }
  const Eigen::MatrixXd normal = h.transpose() * h;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      ldlt.vectorD().minCoeff() <= 1e-12 * ldlt.vectorD().maxCoeff())
    return std::nullopt;
  const Eigen::MatrixXd q = ldlt.solve(Eigen::MatrixXd::Identity(np, np));
  if (!q.allFinite() || q.diagonal().minCoeff() <= 0.0) return std::nullopt;
  const auto ref = 3 + (std::max_element(count.begin(), count.end()) - count.begin());
  Dops d;
  d.hdop = std::sqrt(q(0, 0) + q(1, 1));
  d.vdop = std::sqrt(q(2, 2));
  d.pdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2));
  d.tdop = std::sqrt(q(ref, ref));
  d.gdop = std::sqrt(d.pdop * d.pdop + d.tdop * d.tdop);
  return d;
}

namespace {

// IGG-III iteratively re-weighted fit of the active set, starting from the weights w (0/1
// from the consensus step, or 1 for every active measurement). Returns the fit; w holds the
// final weight factors (0 for inactive or rejected measurements).
RangeFit robustFit(const std::vector<RangeMeasurement>& meas, const std::vector<char>& active,
                   const WlsOptions& opt, const Eigen::Vector3d& start, std::vector<double>& w,
                   const ClockPrior* prior) {
  const size_t n = meas.size();
  RangeFit fit = fitRanges(meas, w, start, opt.max_iterations, opt.convergence_m, prior);
  if (!opt.robust || !fit.ok) return fit;
  for (int k = 0; k < opt.robust_max_iterations; ++k) {
    // Standardised residuals with the a-priori weights of all active measurements:
    // u_i = v_i / sqrt(Qvv_ii), Qvv = R - H (H^T R^-1 H)^-1 H^T.
    std::vector<double> unit(n, 0.0);
    for (size_t i = 0; i < n; ++i) unit[i] = active[i] ? 1.0 : 0.0;
    // One step with an infinite tolerance: its covariance is that of the normal matrix at fit.pos.
    RangeFit base = fitRanges(meas, unit, fit.pos, 1, 1e30, prior);
    if (base.cov.size() == 0) break;
    std::vector<double> u(n, 0.0), abs_u;
    for (size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const int col = base.clock_col[static_cast<size_t>(clockSystemIndex(meas[i].sat.sys))];
      Eigen::VectorXd h = Eigen::VectorXd::Zero(base.cov.rows());
      const Eigen::Vector3d d = meas[i].sat_pos - fit.pos;
      h.head<3>() = -d / d.norm();
      if (col >= 0) h(col) = 1.0;
      const double var = varianceFor(meas[i], fit.residual_m[i]);
      const double qvv = var - h.dot(base.cov * h);
      u[i] = qvv > 1e-6 * var ? fit.residual_m[i] / std::sqrt(qvv) : 0.0;
      abs_u.push_back(std::abs(u[i]));
    }
    // Robust scale (normalised median absolute standardised residual), never below the
    // a-priori 1: a contaminated start then does not reject every measurement at once, and
    // the scale shrinks towards 1 as the outliers lose their weight.
    std::nth_element(abs_u.begin(), abs_u.begin() + static_cast<long>(abs_u.size() / 2), abs_u.end());
    const double scale = std::max(1.0, 1.4826 * abs_u[abs_u.size() / 2]);
    std::vector<double> wn(n, 0.0);
    std::array<int, kNumSystems> per_sys{};
    int nonzero = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double f = u[i] < 0.0 ? opt.robust_negative_factor : 1.0;
      wn[i] = iggWeight(u[i] / scale, f * opt.robust_k0, f * opt.robust_k1);
      if (wn[i] > 0.0) {
        ++nonzero;
        ++per_sys[static_cast<size_t>(clockSystemIndex(meas[i].sat.sys))];
      }
    }
    int nsys = 0;
    for (int c : per_sys) nsys += c > 0 ? 1 : 0;
    const int ncons = prior && prior->any() ? std::max(0, nsys - 1) : 0;  // at most
    if (nonzero + ncons < 3 + nsys + 1) break;  // keep redundancy; stop re-weighting here
    double change = 0.0;
    for (size_t i = 0; i < n; ++i) change = std::max(change, std::abs(wn[i] - w[i]));
    if (change < 1e-3) break;
    RangeFit next = fitRanges(meas, wn, fit.pos, opt.max_iterations, opt.convergence_m, prior);
    if (!next.ok) break;
    fit = std::move(next);
    w = std::move(wn);
  }
  return fit;
}

}  // namespace

WlsResult solveWls(const std::vector<RangeMeasurement>& meas, const WlsOptions& opt,
                   const Eigen::Vector3d& start, const ClockPrior* prior) {
  WlsResult r;
  const size_t n = meas.size();
  r.residual_m.assign(n, kNaNd);
  r.weight.assign(n, 0.0);
  r.used.assign(n, false);
  r.excluded.assign(n, false);
  std::vector<char> active(n, 0);
  for (size_t i = 0; i < n; ++i) active[i] = usable(meas[i]) ? 1 : 0;

  std::vector<double> w(n, 0.0);
  for (size_t i = 0; i < n; ++i) w[i] = active[i] ? 1.0 : 0.0;
  Eigen::Vector3d robust_start = start;
  if (opt.robust && opt.consensus) {
    const RangeFit ls = fitRanges(meas, w, start, opt.max_iterations, opt.convergence_m, prior);
    if (ls.ok) {
      Eigen::Vector3d cpos;
      std::vector<double> cw = consensusWeights(meas, active, ls.pos, opt, &cpos, prior);
      if (!cw.empty()) {
        w = std::move(cw);
        robust_start = cpos;
      } else {
        robust_start = ls.pos;
      }
    }
  }
  RangeFit fit = robustFit(meas, active, opt, robust_start, w, prior);
  r.pos = fit.pos;
  if (!fit.ok) {
    r.reason = fit.reason;
    r.residual_m = fit.residual_m;
    return r;
  }
  if (opt.raim_fde) {
    // FDE over the measurements the robust step kept, with its weights fixed.
    for (size_t i = 0; i < n; ++i) active[i] = active[i] && w[i] > 0.0;
    const Eigen::Vector3d warm = fit.pos;
    SubsetFitFn fn = [&](const std::vector<char>& act) {
      std::vector<double> ws(n, 0.0);
      for (size_t i = 0; i < n; ++i) ws[i] = act[i] ? w[i] : 0.0;
      const RangeFit f = fitRanges(meas, ws, warm, opt.max_iterations, opt.convergence_m, prior);
      return SubsetFitStats{f.ok, f.sse, f.dof};
    };
    const FdeOutcome fde = faultDetectionExclusion(active, fn, opt.raim_pfa, opt.raim_max_exclusions);
    if (fde.exclusions > 0) {
      active = fde.active;
      for (size_t i = 0; i < n; ++i) w[i] = active[i] ? w[i] : 0.0;
      fit = fitRanges(meas, w, warm, opt.max_iterations, opt.convergence_m, prior);
      if (!fit.ok) {
        r.reason = fit.reason;
        return r;
      }
    }
  }
  r.pos = fit.pos;
  r.pos_cov = fit.cov.topLeftCorner<3, 3>();
  r.clock_m = fit.clock_m;
  r.clock_valid = fit.clock_valid;
  r.residual_m = fit.residual_m;
  r.weight = w;
  r.dof = fit.dof;
  r.chi2 = fit.sse;
  r.iterations = fit.iterations;
  r.num_constraints = fit.num_constraints;
  r.chi2_threshold = fit.dof >= 1 ? chiSquareQuantile(1.0 - opt.raim_pfa, fit.dof) : 0.0;
  r.consistent = fit.dof >= 1 && fit.sse <= r.chi2_threshold;
  // DOP clock groups: systems tied together by the clock prior share one clock (the limit of a
  // tight prior); others have their own.
  std::array<int, kNumSystems> dop_group{};
  int tied_ref = -1;
  for (int s = 0; s < kNumSystems; ++s) {
    dop_group[static_cast<size_t>(s)] = s;
    if (r.num_constraints == 0 || !prior || !prior->valid[static_cast<size_t>(s)] ||
        !fit.clock_valid[static_cast<size_t>(s)])
      continue;
    if (tied_ref < 0) tied_ref = s;
    dop_group[static_cast<size_t>(s)] = tied_ref;
  }
  std::vector<AzEl> azel;
  std::vector<int> group;
  for (size_t i = 0; i < n; ++i) {
    r.used[i] = w[i] > 0.0;
    r.excluded[i] = usable(meas[i]) && !r.used[i];
    if (r.used[i]) {
      ++r.num_used;
      azel.push_back(azimuthElevation(r.pos, meas[i].sat_pos));
      group.push_back(dop_group[static_cast<size_t>(clockSystemIndex(meas[i].sat.sys))]);
    }
    if (r.excluded[i]) ++r.num_excluded;
  }
  const auto dops = computeDops(azel, group);
  if (!dops) {
    r.reason = "singular geometry";
    return r;
  }
  r.dops = *dops;
  if (r.dops.gdop > opt.max_gdop) {
    r.reason = fmt::format("GDOP {:.1f} above {:.1f}", r.dops.gdop, opt.max_gdop);
    return r;
  }
  r.valid = true;
  return r;
}

}  // namespace canyon::gnss
