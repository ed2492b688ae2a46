// Integer ambiguity resolution of the RTK window (RtkEstimator::resolve).
//
// Float DD ambiguities a_j = N_i - N_ref (cycles) of the fixable groups, with the joint
// covariance of [p_latest; a] from the window's information matrix H (Sigma = H^-1 columns).
// Candidates come from gnss/ambiguity_resolution.h:
//   1. resolvePartial over every DD ambiguity (LAMBDA + ratio test + bootstrapped success rate,
//      dropping the most doubtful: low elevation, short arc, large variance);
//   2. where that fails and a satellite has two bands with the same reference satellite, wide
//      lane first: N_w = N_1 - N_2 is fixed, N_1 conditioned on it and fixed, N_2 = N_1 - N_w.
//   (rtk.wide_lane_first swaps the order.)
// Each candidate is validated: with the fixed position p_fix = p - Q_pa Q_aa^-1 (a - z), every
// fixed DD phase residual must lie within validation_sigma of its noise. A candidate that fails
// loses its worst ambiguity and the search runs again (at most max_validation_rounds times).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <Eigen/Cholesky>

#include "common/geodesy.h"
#include "estimator/ambiguity_hold.h"
#include "estimator/marginalization.h"
#include "estimator/rtk_estimator.h"
#include "estimator/rtk_groups.h"
#include "gnss/ambiguity_resolution.h"

namespace canyon::estimator {
namespace {

// One DD ambiguity of the window.
struct Dd {
  int i, ref;  // offsets of N_i, N_ref in the covariance
  const PhaseGroupRef* g;
  std::size_t k;  // index in the group (reference is 0)
};

// A candidate fix: DD indices and their integers.
struct Candidate {
  std::vector<int> idx;
  Eigen::VectorXd z;
  double ratio = 0.0;
  bool ok = false;
};

Eigen::VectorXd pick(const Eigen::VectorXd& v, const std::vector<int>& idx, int off = 0) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(off + idx[i]);
  return out;
}

Eigen::MatrixXd pick(const Eigen::MatrixXd& C, const std::vector<int>& r, const std::vector<int>& c, int off = 0) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(c.size()));
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = C(off + r[i], off + c[j]);
  return out;
}

class WindowFixer {
 public:
  WindowFixer(const std::vector<Dd>& dds, const Eigen::VectorXd& a, const Eigen::MatrixXd& C,
              const RtkOptions& opt)
      : dds_(dds), a_(a), C_(C) {
    par_.ratio_threshold = opt.ratio_threshold;
    par_.min_success_rate = opt.min_success_rate;
    par_.min_ambiguities = opt.min_fixed;
    par_.ref_elevation_rad = opt.min_fix_elevation_deg * kDeg;
    wl_.wide_lane = par_;
    wl_.narrow_lane = par_;
  }

  Candidate plain(const std::vector<int>& allowed) const {
    Candidate c;
    const gnss::ParResult r = gnss::resolvePartial(pick(a_, allowed), pick(C_, allowed, allowed, 3), info(allowed), par_);
    c.ratio = r.ratio;
    if (!r.fixed) return c;
    for (int s : r.subset) c.idx.push_back(allowed[static_cast<std::size_t>(s)]);
    c.z = r.fixed_amb;
    c.ok = true;
    return c;
  }

  Candidate wideLaneFirst(const std::vector<int>& allowed) const {
    Candidate c;
    // Pairs (band x, band y) of one satellite, both referenced to the same satellite.
    std::vector<int> i1, i2;
    for (int j : allowed)
      for (int k : allowed) {
        const Dd& x = dds_[static_cast<std::size_t>(j)];
        const Dd& y = dds_[static_cast<std::size_t>(k)];
        if (x.g != y.g && x.g->sigs[x.k]->sat == y.g->sigs[y.k]->sat && x.g->sigs[x.k]->band < y.g->sigs[y.k]->band &&
            x.g->sigs[0]->sat == y.g->sigs[0]->sat) {
          i1.push_back(j);
          i2.push_back(k);
        }
      }
    if (static_cast<int>(i1.size()) < par_.min_ambiguities) return c;
    std::vector<int> both = i1;
    both.insert(both.end(), i2.begin(), i2.end());
    const gnss::WideLaneFirstResult r =
        gnss::resolveWideLaneFirst(pick(a_, i1), pick(a_, i2), pick(C_, both, both, 3), info(i1), wl_);
    c.ratio = r.l1.ratio;
    if (r.both_fixed.empty() || static_cast<int>(r.both_fixed.size()) < par_.min_ambiguities) return c;
    const auto n = static_cast<Eigen::Index>(r.both_fixed.size());
    c.z.resize(2 * n);
    for (Eigen::Index q = 0; q < n; ++q) {
      const auto p = static_cast<std::size_t>(r.both_fixed[static_cast<std::size_t>(q)]);
      c.idx.push_back(i1[p]);
      c.z(q) = r.n1_fixed(q);
    }
    for (Eigen::Index q = 0; q < n; ++q) {
      c.idx.push_back(i2[static_cast<std::size_t>(r.both_fixed[static_cast<std::size_t>(q)])]);
      c.z(n + q) = r.n2_fixed(q);
    }
    c.ok = true;
    return c;
  }

 private:
  std::vector<gnss::AmbiguityInfo> info(const std::vector<int>& idx) const {
    std::vector<gnss::AmbiguityInfo> out;
    for (int j : idx) {
      const Dd& d = dds_[static_cast<std::size_t>(j)];
      gnss::AmbiguityInfo i;
      i.id = j;
      i.elevation_rad = d.g->sigs[d.k]->el;
      i.arc_epochs = d.g->ambs[d.k]->epochs;
      out.push_back(i);
    }
    return out;
  }

  const std::vector<Dd>& dds_;
  const Eigen::VectorXd& a_;
  const Eigen::MatrixXd& C_;
  gnss::ParOptions par_;
  gnss::WideLaneFirstOptions wl_;
};

}  // namespace

// Sigma E = H^-1 E for the window's information matrix H, in tangent coordinates (an attitude
// block of an inertial state has 3 tangent coordinates for its 4 ambient ones). The dense
// solver's last linearization is that matrix; after ceres::Solve it is built here. The block
// Cholesky of the solver's layout (one dense block otherwise) factors it; an H that is not
// positive definite (a direction without information) goes to the pivoted LDLT.
class RtkEstimator::WindowCovariance {
 public:
  explicit WindowCovariance(RtkEstimator& e) {
    if (!e.information_fresh_) {
      const std::vector<double*> blocks = e.window_.variableBlocks();
      for (double* b : blocks) own_.add(e.window_.problem(), b);
      H_own_ = informationMatrix(e.window_.problem(), blocks);
    }
    layout_ = e.information_fresh_ ? &e.dense_.layout() : &own_;
    const Eigen::MatrixXd& H = e.information_fresh_ ? e.dense_.information() : H_own_;
    if (chol_.compute(H, e.information_fresh_ ? e.dense_.groupStarts() : std::vector<int>{0})) {
      ok_ = true;
    } else {
      ldlt_.emplace(H);
      ok_ = ldlt_->info() == Eigen::Success;
    }
  }
  bool ok() const { return ok_; }
  const BlockLayout& layout() const { return *layout_; }
  int offset(const double* b) const { return layout_->find(b)->offset; }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& E) const { return ldlt_ ? Eigen::MatrixXd(ldlt_->solve(E)) : chol_.solve(E); }

 private:
  BlockLayout own_;
  Eigen::MatrixXd H_own_;
  const BlockLayout* layout_ = nullptr;
  BlockCholesky chol_;
  std::optional<Eigen::LDLT<Eigen::MatrixXd>> ldlt_;
  bool ok_ = false;
};

std::optional<Eigen::Matrix3d> RtkEstimator::latestPositionCovariance() {
  const WindowCovariance cov(*this);
  if (!cov.ok()) return std::nullopt;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(cov.layout().tangentSize(), 3);
  E.middleRows(cov.offset(window_.latest()->p), 3).setIdentity();
  return Eigen::Matrix3d(E.transpose() * cov.solve(E));
}

void RtkEstimator::resolve(RtkEpochResult& out, const std::vector<PhaseGroupRef>& groups) {
  const WindowCovariance cov(*this);
  if (!cov.ok()) return;
  const int n = cov.layout().tangentSize();
  EpochState& s = *window_.latest();
  const int ip = cov.offset(s.p);

  std::vector<Dd> dds;
  for (const auto& g : groups) {
    if (!g.factor || !g.fixable) continue;
    for (std::size_t k = 1; k < g.ambs.size(); ++k)
      dds.push_back({cov.offset(g.ambs[k]->value), cov.offset(g.ambs[0]->value), &g, k});
  }
  const int m = static_cast<int>(dds.size());
  // Columns of Sigma needed: position and the DD combinations. Sigma E = H^-1 E.
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, 3 + m);
  for (int j = 0; j < 3; ++j) E(ip + j, j) = 1.0;
  for (int j = 0; j < m; ++j) {
    E(dds[static_cast<std::size_t>(j)].i, 3 + j) = 1.0;
    E(dds[static_cast<std::size_t>(j)].ref, 3 + j) = -1.0;
  }
  const Eigen::MatrixXd C = E.transpose() * cov.solve(E);  // covariance of [p, a]
  out.pos_cov = C.topLeftCorner(3, 3);  // the float solution's, also where nothing can be fixed
  if (m < opt_.min_fixed) return;
  Eigen::VectorXd a(m);
  for (int j = 0; j < m; ++j) {
    const Dd& d = dds[static_cast<std::size_t>(j)];
    a(j) = d.g->ambs[d.k]->value[0] - d.g->ambs[0]->value[0];
  }

  const WindowFixer fixer(dds, a, C, opt_);
  std::vector<int> allowed(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) allowed[static_cast<std::size_t>(j)] = j;
  for (int round = 0; round <= opt_.max_validation_rounds; ++round) {
    Candidate c = opt_.wide_lane_first ? fixer.wideLaneFirst(allowed) : fixer.plain(allowed);
    out.ratio = std::max(out.ratio, c.ratio);
    if (!c.ok) c = opt_.wide_lane_first ? fixer.plain(allowed) : fixer.wideLaneFirst(allowed);
    out.ratio = std::max(out.ratio, c.ratio);
    if (!c.ok) return;
    const int k = static_cast<int>(c.idx.size());
    const Eigen::MatrixXd Qaa = pick(C, c.idx, c.idx, 3);
    Eigen::MatrixXd Qpa(3, k);
    for (int j = 0; j < k; ++j) Qpa.col(j) = C.block(0, 3 + c.idx[static_cast<std::size_t>(j)], 3, 1);
    const Eigen::LDLT<Eigen::MatrixXd> qaa(Qaa);
    const Eigen::Vector3d p_fix = out.pos - Qpa * qaa.solve(pick(a, c.idx) - c.z);

    // Validation: each fixed DD phase residual within validation_sigma of its noise.
    int worst = -1;
    double worst_norm = opt_.validation_sigma;
    for (int j = 0; j < k; ++j) {
      const Dd& d = dds[static_cast<std::size_t>(c.idx[static_cast<std::size_t>(j)])];
      const PhaseGroupRef& g = *d.g;
      Eigen::VectorXd amb(static_cast<int>(g.ambs.size()));
      for (std::size_t i = 0; i < g.ambs.size(); ++i) amb(static_cast<int>(i)) = g.ambs[i]->value[0];
      amb(static_cast<int>(d.k)) = amb(0) + c.z(j);
      const double r = g.factor->rawResiduals(p_fix, amb)(static_cast<int>(d.k) - 1);
      const double sig = std::hypot(g.sigma_m[0], g.sigma_m[d.k]);
      if (std::abs(r) / sig > worst_norm) worst_norm = std::abs(r) / sig, worst = c.idx[static_cast<std::size_t>(j)];
    }
    if (worst >= 0) {
      allowed.erase(std::find(allowed.begin(), allowed.end(), worst));
      continue;
    }
    out.quality = 1;
    out.pos = p_fix;
    out.pos_cov = out.pos_cov - Qpa * qaa.solve(Qpa.transpose());
    out.ratio = c.ratio;
    out.num_fixed = k;
    if (opt_.fix_and_hold)
      for (int j = 0; j < k; ++j) {
        const Dd& d = dds[static_cast<std::size_t>(c.idx[static_cast<std::size_t>(j)])];
        Ambiguity* ai = d.g->ambs[d.k];
        if (ai->held) continue;
        window_.problem().AddResidualBlock(new AmbiguityHold(c.z(j), opt_.hold_sigma_cyc), nullptr, ai->value,
                                           d.g->ambs[0]->value);
        ai->held = true;
      }
    return;
  }
}

}  // namespace canyon::estimator
