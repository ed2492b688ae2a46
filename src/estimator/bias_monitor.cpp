#include "estimator/bias_monitor.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>

#include "estimator/dd_factors.h"

namespace canyon::estimator {

namespace {

// Hypotheses are searched this far (the window restarts 100 m from the SPP fix); one beyond
// max_offset_m is found, so that a consensus that far is not acted on rather than replaced by a
// nearer, partial one.
constexpr double kFarthest = 100.0;

// z_i = (x_i - c) / sigma_i of one group at delta, x_i = e_i + u_i^T delta and c the median of the
// x_i weighted by 1 / sigma_i^2 (the group's clock); `xw` is scratch space.
void groupResiduals(const BiasGroup& g, const Eigen::Vector3d& delta, std::vector<std::pair<double, double>>& xw,
                    std::vector<double>& z) {
  xw.clear();
  z.clear();
  for (const BiasSignal& s : g.sigs) {
    z.push_back(s.e + s.u.dot(delta));
    xw.emplace_back(z.back(), 1.0 / (s.sigma * s.sigma));
  }
  std::sort(xw.begin(), xw.end());
  double total = 0.0;
  for (const auto& [x, w] : xw) total += w;
  double acc = 0.0, clock = xw.back().first;
  for (const auto& [x, w] : xw)
    if ((acc += w) >= 0.5 * total) {
      clock = x;
      break;
    }
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = (z[i] - clock) / g.sigs[i].sigma;
}

}  // namespace

void WindowBiasMonitor::addEpoch(const gnss::SdEpoch& sd, const Eigen::Vector3d& p,
                                 const std::vector<double>& sigma_sd) {
  if (!t0_) t0_ = sd.time;
  const double t = sd.time - *t0_;
  if (t < last_t_) clear();  // time went back: nothing before is comparable
  last_t_ = t;
  std::map<std::pair<int, char>, BiasGroup> by_group;
  for (std::size_t i = 0; i < sd.signals.size() && i < sigma_sd.size(); ++i) {
    const gnss::SignalSd& x = sd.signals[i];
    if (!std::isfinite(sigma_sd[i]) || sigma_sd[i] <= 0.0 || !std::isfinite(x.code_m)) continue;
    BiasSignal b;
    b.u = (x.sat_pos_rover - p).normalized();
    b.e = x.code_m - (sagnacRange(x.sat_pos_rover, p) - x.base_range_m);
    b.sigma = sigma_sd[i];
    b.sat = gnss::systemIndex(x.sat.sys) * 256 + x.sat.prn;
    by_group[{gnss::systemIndex(x.sat.sys), x.band}].sigs.push_back(b);
  }
  for (auto& [key, g] : by_group)
    if (g.sigs.size() >= 2) {
      g.t = t;
      g.p = p;
      groups_.push_back(std::move(g));
    }
  while (!groups_.empty() && groups_.front().t < t - opt_.span_s) groups_.pop_front();
}

double WindowBiasMonitor::cost(const Eigen::Vector3d& delta, int* inliers) const {
  const double c2 = opt_.truncation * opt_.truncation;
  double c = 0.0;
  int n = 0;
  std::vector<std::pair<double, double>> xw;
  std::vector<double> z;
  for (const BiasGroup& g : groups_) {
    groupResiduals(g, delta, xw, z);
    for (const double zi : z) {
      n += zi * zi < c2 ? 1 : 0;
      c += std::min(zi * zi, c2);
    }
  }
  if (inliers) *inliers = n;
  return c;
}

Eigen::Matrix3d WindowBiasMonitor::refine(const Eigen::Vector3d& at, Eigen::Vector3d* delta) const {
  const double c2 = opt_.truncation * opt_.truncation;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  std::vector<std::pair<double, double>> xw;
  std::vector<double> z;
  std::vector<const BiasSignal*> in;
  for (const BiasGroup& grp : groups_) {
    groupResiduals(grp, at, xw, z);
    in.clear();
    for (std::size_t i = 0; i < z.size(); ++i)
      if (z[i] * z[i] < c2) in.push_back(&grp.sigs[i]);
    if (in.size() < 2) continue;
    // The clock eliminated: rows centred on the inliers' weighted means.
    double wsum = 0.0, e_mean = 0.0;
    Eigen::Vector3d u_mean = Eigen::Vector3d::Zero();
    for (const BiasSignal* s : in) {
      const double w = 1.0 / (s->sigma * s->sigma);
      wsum += w;
      e_mean += w * s->e;
      u_mean += w * s->u;
    }
    e_mean /= wsum;
    u_mean /= wsum;
    for (const BiasSignal* s : in) {
      const double w = 1.0 / (s->sigma * s->sigma);
      const Eigen::Vector3d a = s->u - u_mean;
      N += w * a * a.transpose();
      g -= w * a * (s->e - e_mean);
    }
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  *delta = ldlt.info() == Eigen::Success ? Eigen::Vector3d(ldlt.solve(g)) : at;
  if (!delta->allFinite()) *delta = at;
  return N;
}

std::optional<BiasVerdict> WindowBiasMonitor::check() {
  if (groups_.size() < 10 || last_t_ - last_check_t_ < opt_.interval_s - 1e-6 ||
      groups_.back().t - groups_.front().t < 0.5 * opt_.span_s)
    return std::nullopt;
  last_check_t_ = last_t_;
  BiasVerdict v;
  std::vector<const BiasGroup*> pool;  // for the triplets: groups, and the better half of the signals
  std::vector<double> sig;
  for (const BiasGroup& g : groups_) {
    v.signals += static_cast<int>(g.sigs.size());
    pool.push_back(&g);
    for (const BiasSignal& s : g.sigs) sig.push_back(s.sigma);
  }
  std::nth_element(sig.begin(), sig.begin() + static_cast<std::ptrdiff_t>(sig.size() / 2), sig.end());
  const double sig_median = sig[sig.size() / 2];

  v.cost_window = cost(Eigen::Vector3d::Zero(), &v.inliers_window);
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_cost = v.cost_window;
  auto consider = [&](const Eigen::Vector3d& d) {
    if (!d.allFinite() || d.norm() > kFarthest) return;
    if (const double c = cost(d, nullptr); c < best_cost) best_cost = c, best = d;
  };
  consider(last_offset_);
  auto next = [this]() {  // xorshift64: deterministic, so runs are reproducible
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 7;
    rng_ ^= rng_ << 17;
    return rng_;
  };
  for (int h = 0; h < opt_.hypotheses; ++h) {
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    int sats[3];
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      const BiasGroup& g = *pool[next() % pool.size()];
      const auto ref = std::min_element(g.sigs.begin(), g.sigs.end(),
                                        [](const BiasSignal& x, const BiasSignal& y) { return x.sigma < y.sigma; });
      const BiasSignal& s = g.sigs[next() % g.sigs.size()];
      sats[k] = s.sat;
      ok = &s != &*ref && s.sigma <= sig_median && (k < 1 || sats[k] != sats[0]) && (k < 2 || sats[k] != sats[1]);
      A.row(k) = (s.u - ref->u).transpose();  // (u_i - u_j)^T delta = -(e_i - e_j)
      b(k) = -(s.e - ref->e);
    }
    if (!ok) continue;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
    if (lu.rank() < 3 || std::abs(lu.determinant()) < 1e-3) continue;  // near-coplanar rows: no position
    consider(lu.solve(b));
  }
  for (int it = 0; it < 4; ++it) {
    Eigen::Vector3d d;
    refine(best, &d);
    const double before = best_cost;
    consider(d);
    if (best_cost >= before) break;
  }
  Eigen::Vector3d unused;
  const Eigen::Matrix3d N = refine(best, &unused);
  int epochs = 1;  // distinct epochs in the buffer
  for (std::size_t i = 1; i < groups_.size(); ++i) epochs += groups_[i].t != groups_[i - 1].t ? 1 : 0;
  // The distance between the buffer's ends, not the path: at a standstill the window's position
  // jitters by decimetres per epoch, which would add up to metres of path.
  const double travelled = (groups_.back().p - groups_.front().p).norm();
  const double independent = std::max(1.0, travelled / opt_.decorrelation_m);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(N);
  if (lu.rank() == 3) v.covariance = lu.inverse() * std::max(1.0, epochs / independent);
  v.offset = best;
  v.cost_offset = cost(best, &v.inliers_offset);
  last_offset_ = best;
  const double max_var = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(v.covariance).eigenvalues().maxCoeff();
  v.off = best.norm() >= opt_.min_offset_m && best.norm() <= opt_.max_offset_m &&
          v.cost_window - v.cost_offset >= opt_.min_gain && max_var <= opt_.max_sigma_m * opt_.max_sigma_m;
  return v;
}

}  // namespace canyon::estimator
