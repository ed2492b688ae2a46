#include "estimator/rtk_estimator.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "common/geodesy.h"
#include "estimator/dd_factors.h"
#include "estimator/marginalization.h"
#include "estimator/motion_factors.h"
#include "gnss/lambda.h"

namespace canyon::estimator {

using gnss::SatId;
using gnss::SignalSd;

// One DD phase group of the current epoch, as added to the problem.
struct PhaseGroupRef {
  std::vector<const SignalSd*> sigs;   // reference first
  std::vector<AmbiguityKey> keys;
  std::vector<Ambiguity*> ambs;
  std::vector<double> sigma_m;         // SD sigma per satellite
  DdPhaseFactor* factor = nullptr;
  ceres::ResidualBlockId id = nullptr;
  bool fixable = true;
};

namespace {

struct CodeGroupRef {
  std::vector<const SignalSd*> sigs;
  std::vector<double> sigma_m;
  DdCodeFactor* factor = nullptr;
  ceres::ResidualBlockId id = nullptr;
};

// Hold constraint of a fixed DD ambiguity: r = (N_i - N_ref - z) / sigma.
class AmbiguityHold : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  AmbiguityHold(double z, double sigma) : z_(z), w_(1.0 / sigma) {}
  bool Evaluate(double const* const* x, double* r, double** j) const override {
    r[0] = w_ * (x[0][0] - x[1][0] - z_);
    if (j) {
      if (j[0]) j[0][0] = w_;
      if (j[1]) j[1][0] = -w_;
    }
    return true;
  }

 private:
  double z_, w_;
};

std::vector<DdSatellite> ddSatellites(const std::vector<const SignalSd*>& sigs, const std::vector<double>& sigma,
                                      bool phase) {
  std::vector<DdSatellite> out;
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    DdSatellite d;
    d.sat_pos_rover = sigs[i]->sat_pos_rover;
    d.base_range_m = sigs[i]->base_range_m;
    d.sd_obs_m = phase ? sigs[i]->phase_m : sigs[i]->code_m;
    d.sd_sigma_m = sigma[i];
    d.wavelength_m = phase ? sigs[i]->wavelength_m : 0.0;
    out.push_back(d);
  }
  return out;
}

// Normalised DD residuals r_i / sqrt(C_ii) of a group.
Eigen::VectorXd normalised(const Eigen::VectorXd& raw, const std::vector<double>& sigma) {
  Eigen::VectorXd n(raw.size());
  for (int i = 0; i < raw.size(); ++i)
    n(i) = raw(i) / std::sqrt(sigma[0] * sigma[0] + sigma[static_cast<std::size_t>(i + 1)] * sigma[static_cast<std::size_t>(i + 1)]);
  return n;
}

// Bootstrapped success rate from the conditional variances of the decorrelated ambiguities
// (Teunissen 1998): P = prod_i (2 Phi(1 / (2 sqrt(D_i))) - 1) = prod_i erf(1 / (2 sqrt(2 D_i))).
double successRate(const Eigen::VectorXd& D) {
  double p = 1.0;
  for (int i = 0; i < D.size(); ++i) p *= std::erf(1.0 / (2.0 * std::sqrt(2.0 * std::max(D(i), 1e-12))));
  return p;
}

}  // namespace

RtkEstimator::RtkEstimator(RtkOptions opt, const gnss::NavData& nav, const Eigen::Vector3d& base_pos)
    : opt_(std::move(opt)), nav_(nav), base_pos_(base_pos), window_(opt_.window_epochs), cmp_(opt_.stochastic) {
  const Geodetic g = ecefToGeodetic(base_pos);
  R_enu_ecef_ = rotEcefToEnu(g.lat, g.lon);
}

void RtkEstimator::updateArcs(const gnss::SdEpoch& sd, double dt) {
  for (const SignalSd& s : sd.signals) {
    ArcState& a = arcs_[{s.sat, s.band}];
    const double gap = a.have ? sd.time - a.last_t : 1e9;
    bool slip = !a.have || s.rover_lli || s.base_lli || gap > std::max(5.0, 3.0 * dt);
    // Doppler-versus-phase: the SD phase change (m) must follow the rover range-rate change
    // measured by Doppler (RINEX: lambda * dPhi ~ -lambda * D dt); the base is static and its
    // own rate is removed in the single difference, so compare against the code-predicted trend.
    if (!slip && std::isfinite(s.rover_doppler_hz) && a.last_range_rate != 0.0) {
      const double rate = -s.rover_doppler_hz * s.wavelength_m;
      const double dphase = s.phase_m - a.last_phase_m;
      const double dcode = s.code_m - a.last_code_m;
      // Phase and code changes agree to code noise; a slip of k cycles shows as k lambda.
      (void)rate;
      if (std::abs(dphase - dcode) > 5.0 + 0.5 * gap) slip = true;
    }
    if (slip && a.have) ++a.arc;
    a.have = true;
    a.last_t = sd.time;
    a.last_phase_m = s.phase_m;
    a.last_code_m = s.code_m;
    a.last_range_rate = std::isfinite(s.rover_doppler_hz) ? -s.rover_doppler_hz * s.wavelength_m : 0.0;
    cmp_.update(s.sat, s.band, sd.time, s.rover_code_m, s.rover_phase_cyc * s.wavelength_m, slip);
  }
}

double RtkEstimator::solve(int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  // The window starts at the last solution, so the problem is nearly linear: a large initial trust
  // region lets Levenberg-Marquardt take the Gauss-Newton step at once.
  so.initial_trust_region_radius = 1e8;
  so.function_tolerance = 1e-8;
  so.parameter_tolerance = 1e-8;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &window_.problem(), &sum);
  return sum.final_cost;
}

void RtkEstimator::addDoppler(const gnss::SdEpoch& sd, EpochState& s) {
  std::set<SatId> seen;
  const Eigen::Map<const Eigen::Vector3d> p(s.p);
  for (const SignalSd& x : sd.signals) {
    if (!std::isfinite(x.rover_doppler_hz) || x.rover_doppler_hz == 0.0 || seen.count(x.sat)) continue;
    seen.insert(x.sat);
    const Eigen::Vector3d u = (x.sat_pos_rover - p).normalized();
    const double sig = opt_.sigma_doppler_mps / std::max(std::sin(x.el), 0.1);
    window_.problem().AddResidualBlock(
        new DopplerFactor(u, x.sat_vel, x.sat_clock_drift_mps, -x.rover_doppler_hz * x.wavelength_m, sig),
        new ceres::HuberLoss(3.0), s.v, s.d);
  }
}

RtkEpochResult RtkEstimator::process(const gnss::ObsEpoch& rover, const gnss::ObsEpoch& base, double age_s,
                                     const Eigen::Vector3d& apriori,
                                     const std::optional<Eigen::Vector3d>& apriori_vel) {
  RtkEpochResult out;
  out.time = rover.time;
  out.age_s = age_s;
  EpochState* prev = window_.latest();
  double dt = prev ? rover.time - prev->time : 0.0;
  Eigen::Vector3d p0 = apriori;
  if (prev) {
    p0 = Eigen::Map<const Eigen::Vector3d>(prev->p) + dt * Eigen::Map<const Eigen::Vector3d>(prev->v);
    // A long gap, or a prediction far from the code solution, means the window no longer holds.
    if (dt <= 0.0 || dt > opt_.max_gap_s || (p0 - apriori).norm() > 100.0) {
      window_.reset();
      arcs_.clear();
      prev = nullptr;
      p0 = apriori;
      dt = 0.0;
    }
  }
  const gnss::SdEpoch sd = gnss::singleDifferences(rover, base, age_s, nav_, base_pos_, p0, opt_.sd);
  updateArcs(sd, dt);

  EpochState& s = window_.addEpoch(rover.time);
  Eigen::Map<Eigen::Vector3d>(s.p) = p0;
  if (prev) {
    std::copy(prev->v, prev->v + 3, s.v);
    s.d[0] = prev->d[0];
    window_.problem().AddResidualBlock(new ConstantVelocityFactor(dt, opt_.q_horizontal, opt_.q_vertical, R_enu_ecef_),
                                       nullptr, prev->p, prev->v, s.p, s.v);
    window_.problem().AddResidualBlock(new ClockDriftFactor(dt, opt_.clock_drift_sigma), nullptr, prev->d, s.d);
  } else if (apriori_vel) {
    Eigen::Map<Eigen::Vector3d>(s.v) = *apriori_vel;
  }
  addDoppler(sd, s);

  // Groups by system and band; the reference is the highest satellite.
  std::map<std::pair<int, char>, std::vector<const SignalSd*>> by_group;
  for (const SignalSd& x : sd.signals) by_group[{gnss::systemIndex(x.sat.sys), x.band}].push_back(&x);
  std::vector<CodeGroupRef> code_groups;
  std::vector<PhaseGroupRef> phase_groups;
  std::set<SatId> sats;
  for (auto& [key, sigs] : by_group) {
    if (sigs.size() < 2) continue;
    std::stable_sort(sigs.begin(), sigs.end(), [](const SignalSd* a, const SignalSd* b) { return a->el > b->el; });
    CodeGroupRef cg;
    PhaseGroupRef pg;
    pg.fixable = sigs[0]->sat.sys != gnss::System::GLO || opt_.glonass_ar;
    for (const SignalSd* x : sigs) {
      sats.insert(x->sat);
      // Rover and base errors are independent and alike: SD variance = 2 sigma^2.
      cg.sigs.push_back(x);
      cg.sigma_m.push_back(std::sqrt(2.0 * cmp_.codeVariance(x->sat, x->band, x->el, x->cn0_dbhz)));
      pg.sigs.push_back(x);
      pg.sigma_m.push_back(std::sqrt(2.0 * cmp_.phaseVariance(x->sat, x->band, x->el, x->cn0_dbhz)));
      const AmbiguityKey k{x->sat, x->band, arcs_[{x->sat, x->band}].arc};
      Ambiguity& a = window_.ambiguity(k, (x->phase_m - x->code_m) / x->wavelength_m,
                                       opt_.amb_prior_sigma_m / x->wavelength_m);
      a.last_used = rover.time;
      ++a.epochs;
      pg.keys.push_back(k);
      pg.ambs.push_back(&a);
    }
    code_groups.push_back(std::move(cg));
    phase_groups.push_back(std::move(pg));
  }
  auto addCode = [&](CodeGroupRef& g) {
    g.factor = new DdCodeFactor(ddSatellites(g.sigs, g.sigma_m, false));
    g.id = window_.problem().AddResidualBlock(g.factor, nullptr, s.p);
  };
  auto addPhase = [&](PhaseGroupRef& g) {
    g.factor = new DdPhaseFactor(ddSatellites(g.sigs, g.sigma_m, true));
    std::vector<double*> params{s.p};
    for (Ambiguity* a : g.ambs) params.push_back(a->value);
    g.id = window_.problem().AddResidualBlock(g.factor, nullptr, params);
  };
  for (auto& g : code_groups) addCode(g);
  for (auto& g : phase_groups) addPhase(g);
  out.num_sats = static_cast<int>(sats.size());

  solve(10);
  // Outlier rejection: drop the worst DD (code or phase) beyond outlier_sigma and solve again.
  for (int round = 0; round < opt_.max_outlier_rounds; ++round) {
    double worst = opt_.outlier_sigma;
    int wg = -1, wi = -1;
    bool wphase = false;
    const Eigen::Map<const Eigen::Vector3d> p(s.p);
    for (std::size_t g = 0; g < code_groups.size(); ++g) {
      if (!code_groups[g].factor) continue;
      const Eigen::VectorXd n = normalised(code_groups[g].factor->rawResiduals(p), code_groups[g].sigma_m);
      for (int i = 0; i < n.size(); ++i)
        if (std::abs(n(i)) > worst) worst = std::abs(n(i)), wg = static_cast<int>(g), wi = i + 1, wphase = false;
    }
    for (std::size_t g = 0; g < phase_groups.size(); ++g) {
      auto& pg = phase_groups[g];
      if (!pg.factor) continue;
      Eigen::VectorXd amb(static_cast<int>(pg.ambs.size()));
      for (std::size_t i = 0; i < pg.ambs.size(); ++i) amb(static_cast<int>(i)) = pg.ambs[i]->value[0];
      const Eigen::VectorXd n = normalised(pg.factor->rawResiduals(p, amb), pg.sigma_m);
      for (int i = 0; i < n.size(); ++i)
        if (std::abs(n(i)) > worst) worst = std::abs(n(i)), wg = static_cast<int>(g), wi = i + 1, wphase = true;
    }
    if (wg < 0) break;
    ++out.rejected;
    const auto gi = static_cast<std::size_t>(wg), si = static_cast<std::size_t>(wi);
    if (wphase) {
      auto& pg = phase_groups[gi];
      window_.problem().RemoveResidualBlock(pg.id);
      ++arcs_[{pg.sigs[si]->sat, pg.sigs[si]->band}].arc;  // a phase outlier is treated as a slip
      pg.sigs.erase(pg.sigs.begin() + wi);
      pg.sigma_m.erase(pg.sigma_m.begin() + wi);
      pg.keys.erase(pg.keys.begin() + wi);
      pg.ambs.erase(pg.ambs.begin() + wi);
      pg.factor = nullptr;
      if (pg.sigs.size() >= 2) addPhase(pg);
    } else {
      auto& cg = code_groups[gi];
      window_.problem().RemoveResidualBlock(cg.id);
      cg.sigs.erase(cg.sigs.begin() + wi);
      cg.sigma_m.erase(cg.sigma_m.begin() + wi);
      cg.factor = nullptr;
      if (cg.sigs.size() >= 2) addCode(cg);
    }
    solve(5);
  }

  bool any_phase = false;
  for (const auto& g : phase_groups) any_phase |= g.factor != nullptr;
  bool any_code = false;
  for (const auto& g : code_groups) any_code |= g.factor != nullptr;
  out.valid = any_code || any_phase;
  out.pos = Eigen::Map<const Eigen::Vector3d>(s.p);
  out.vel = Eigen::Map<const Eigen::Vector3d>(s.v);
  out.quality = any_phase ? 2 : 4;
  if (out.valid) resolve(out, phase_groups);
  window_.marginalizeOld();
  return out;
}

void RtkEstimator::resolve(RtkEpochResult& out, const std::vector<PhaseGroupRef>& groups) {
  // Covariance of the window: H^-1 over every variable block (tangent = ambient here).
  const std::vector<double*> blocks = window_.variableBlocks();
  std::map<const double*, int> offset;
  int n = 0;
  for (double* b : blocks) {
    offset[b] = n;
    n += window_.problem().ParameterBlockSize(b);
  }
  const Eigen::MatrixXd H = informationMatrix(window_.problem(), blocks);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  if (ldlt.info() != Eigen::Success) return;
  EpochState& s = *window_.latest();
  const int ip = offset[s.p];

  // DD ambiguities of the fixable groups: a = N_i - N_ref.
  struct Dd {
    int i, ref;        // offsets of N_i, N_ref
    double el;
    int epochs;
    const PhaseGroupRef* g;
    std::size_t k;     // index in the group
  };
  std::vector<Dd> dds;
  for (const auto& g : groups) {
    if (!g.factor || !g.fixable) continue;
    for (std::size_t k = 1; k < g.ambs.size(); ++k)
      dds.push_back({offset[g.ambs[k]->value], offset[g.ambs[0]->value], g.sigs[k]->el, g.ambs[k]->epochs, &g, k});
  }
  const int m = static_cast<int>(dds.size());
  if (m < opt_.min_fixed) return;
  // Columns of Sigma needed: position and the ambiguities involved. Sigma = H^-1 e_j.
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, 3 + m);
  for (int j = 0; j < 3; ++j) E(ip + j, j) = 1.0;
  for (int j = 0; j < m; ++j) {
    E(dds[static_cast<std::size_t>(j)].i, 3 + j) = 1.0;
    E(dds[static_cast<std::size_t>(j)].ref, 3 + j) = -1.0;
  }
  const Eigen::MatrixXd S = ldlt.solve(E);       // n x (3+m) = Sigma D^T
  const Eigen::MatrixXd C = E.transpose() * S;   // covariance of [p, a]
  Eigen::VectorXd a(m);
  for (int j = 0; j < m; ++j) {
    const auto& d = dds[static_cast<std::size_t>(j)];
    a(j) = d.g->ambs[d.k]->value[0] - d.g->ambs[0]->value[0];
  }
  out.pos_cov = C.topLeftCorner(3, 3);

  // Partial fixing: drop the weakest ambiguity (low elevation, short arc, large variance) until
  // the subset passes the ratio test and the success-rate bound.
  std::vector<int> subset(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) subset[static_cast<std::size_t>(j)] = j;
  auto score = [&](int j) {
    const auto& d = dds[static_cast<std::size_t>(j)];
    const double var = C(3 + j, 3 + j);
    return (d.el < opt_.min_fix_elevation_deg * kDeg ? 100.0 : 0.0) + (d.epochs < 3 ? 10.0 : 0.0) + var;
  };
  std::stable_sort(subset.begin(), subset.end(), [&](int x, int y) { return score(x) < score(y); });
  while (static_cast<int>(subset.size()) >= opt_.min_fixed) {
    const int k = static_cast<int>(subset.size());
    Eigen::VectorXd as(k);
    Eigen::MatrixXd Qs(k, k);
    for (int i = 0; i < k; ++i) {
      as(i) = a(subset[static_cast<std::size_t>(i)]);
      for (int j = 0; j < k; ++j) Qs(i, j) = C(3 + subset[static_cast<std::size_t>(i)], 3 + subset[static_cast<std::size_t>(j)]);
    }
    const gnss::LambdaResult lr = gnss::lambdaSearch(as, Qs, 2);
    if (lr.ok && lr.sq_norms.size() == 2) {
      const double ratio = lr.sq_norms(1) / std::max(lr.sq_norms(0), 1e-12);
      if (ratio >= opt_.ratio_threshold && successRate(lr.D) >= opt_.min_success_rate) {
        const Eigen::VectorXd z = lr.candidates.col(0);
        // Fixed position: p - Q_pa Q_aa^-1 (a - z).
        Eigen::MatrixXd Qpa(3, k);
        for (int j = 0; j < k; ++j) Qpa.col(j) = C.block(0, 3 + subset[static_cast<std::size_t>(j)], 3, 1);
        const Eigen::LDLT<Eigen::MatrixXd> qaa(Qs);
        const Eigen::Vector3d p_fix = out.pos - Qpa * qaa.solve(as - z);
        // Validation: the fixed DD phase residuals stay within their noise.
        bool ok = true;
        for (int j = 0; j < k && ok; ++j) {
          const auto& d = dds[static_cast<std::size_t>(subset[static_cast<std::size_t>(j)])];
          const auto& g = *d.g;
          Eigen::VectorXd amb(static_cast<int>(g.ambs.size()));
          for (std::size_t i = 0; i < g.ambs.size(); ++i) amb(static_cast<int>(i)) = g.ambs[i]->value[0];
          amb(static_cast<int>(d.k)) = amb(0) + z(j);
          const double r = g.factor->rawResiduals(p_fix, amb)(static_cast<int>(d.k) - 1);
          const double sig = std::sqrt(g.sigma_m[0] * g.sigma_m[0] + g.sigma_m[d.k] * g.sigma_m[d.k]);
          ok = std::abs(r) <= opt_.validation_sigma * sig;
        }
        if (ok) {
          out.quality = 1;
          out.pos = p_fix;
          out.pos_cov = out.pos_cov - Qpa * qaa.solve(Qpa.transpose());
          out.ratio = ratio;
          out.num_fixed = k;
          if (opt_.fix_and_hold)
            for (int j = 0; j < k; ++j) {
              const auto& d = dds[static_cast<std::size_t>(subset[static_cast<std::size_t>(j)])];
              Ambiguity* ai = d.g->ambs[d.k];
              if (ai->held) continue;
              window_.problem().AddResidualBlock(new AmbiguityHold(z(j), opt_.hold_sigma_cyc), nullptr, ai->value,
                                                 d.g->ambs[0]->value);
              ai->held = true;
            }
          return;
        }
      }
      out.ratio = std::max(out.ratio, ratio);
    }
    subset.pop_back();
  }
}

}  // namespace canyon::estimator
