#include "estimator/rtk_estimator.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "common/geodesy.h"
#include "estimator/dd_factors.h"
#include "estimator/innovation_gate.h"
#include "estimator/marginalization.h"
#include "estimator/motion_factors.h"
#include "estimator/rtk_groups.h"

namespace canyon::estimator {

using gnss::SatId;
using gnss::SignalSd;

namespace {

struct CodeGroupRef {
  std::vector<const SignalSd*> sigs;
  std::vector<double> sigma_m;
  DdCodeFactor* factor = nullptr;
  ceres::ResidualBlockId id = nullptr;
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

}  // namespace

RtkEstimator::RtkEstimator(RtkOptions opt, const gnss::NavData& nav, const Eigen::Vector3d& base_pos)
    : opt_(std::move(opt)), nav_(nav), base_pos_(base_pos), window_(opt_.window_epochs), cmp_(opt_.stochastic),
      bias_monitor_(opt_.bias) {
  const Geodetic g = ecefToGeodetic(base_pos);
  R_enu_ecef_ = rotEcefToEnu(g.lat, g.lon);
}

void RtkEstimator::setGlonassChannels(const std::map<int, int>& rover, const std::map<int, int>& base) {
  rover_slips_ = gnss::CycleSlipDetector({}, rover);
  base_slips_ = gnss::CycleSlipDetector({}, base);
}

void RtkEstimator::updateArcs(const gnss::SdEpoch& sd, double dt) {
  std::map<std::pair<SatId, char>, bool> slipped;
  for (const SignalSd& s : sd.signals) {
    ArcState& a = arcs_[{s.sat, s.band}];
    const double gap = a.have ? sd.time - a.last_t : 1e9;
    // The detectors (cycle_slip.h: LLI, half cycle, gap, geometry-free, Melbourne-Wubbena,
    // Doppler-phase) run on each receiver; a new arc in either is a new SD ambiguity.
    const int rover_arc = rover_slips_.arcId(s.sat, s.band, s.attr);
    const int base_arc = base_slips_.arcId(s.sat, s.band, s.attr);
    const bool slip = !a.have || gap > std::max(5.0, 3.0 * dt) || rover_arc != a.rover_arc || base_arc != a.base_arc;
    if (slip && a.have) ++a.arc;
    a.have = true;
    a.last_t = sd.time;
    a.rover_arc = rover_arc;
    a.base_arc = base_arc;
    slipped[{s.sat, s.band}] = slip;
  }

  // Dual-frequency ionosphere change on the rover for the CMP model, from the epoch difference
  // of GF = lambda_a Phi_a - lambda_b Phi_b = -I_a (1 - f_a^2 / f_b^2) + const (no slip on
  // either signal); I on band x is I_a f_a^2 / f_x^2. Single-frequency satellites get NaN and
  // CmpTracker removes the slow trend instead.
  std::map<SatId, std::pair<const SignalSd*, const SignalSd*>> pairs;
  for (const SignalSd& s : sd.signals) {
    auto& pr = pairs[s.sat];
    if (!pr.first) pr.first = &s;
    else if (!pr.second && s.band != pr.first->band) pr.second = &s;
  }
  std::map<SatId, double> d_iono_first;  // dI on the satellite's first band, m
  for (const auto& [sat, pr] : pairs) {
    if (!pr.second) {
      last_gf_.erase(sat);
      continue;
    }
    const SignalSd& x = *pr.first;
    const SignalSd& y = *pr.second;
    const double gf = x.rover_phase_cyc * x.wavelength_m - y.rover_phase_cyc * y.wavelength_m;
    const double k = 1.0 - (x.freq_hz * x.freq_hz) / (y.freq_hz * y.freq_hz);
    const auto it = last_gf_.find(sat);
    if (it != last_gf_.end() && !slipped[{sat, x.band}] && !slipped[{sat, y.band}] && std::isfinite(gf) && k != 0.0)
      d_iono_first[sat] = -(gf - it->second) / k;
    last_gf_[sat] = gf;
  }

  for (const SignalSd& s : sd.signals) {
    double d_iono = gnss::kNaN;
    if (auto it = d_iono_first.find(s.sat); it != d_iono_first.end()) {
      const double fa = pairs[s.sat].first->freq_hz;
      d_iono = it->second * (fa * fa) / (s.freq_hz * s.freq_hz);
    }
    cmp_.update(s.sat, s.band, sd.time, s.rover_code_m, s.rover_phase_cyc * s.wavelength_m,
                slipped[{s.sat, s.band}], d_iono);
    cmp_.observeCn0(s.sat, s.band, s.el, s.cn0_dbhz);
  }
}

double RtkEstimator::solve(int max_iterations, bool reuse_linearization) {
  if (opt_.solver != "ceres") {
    DenseSolverOptions o;
    o.max_iterations = max_iterations;
    o.reuse_linearization = reuse_linearization;
    const DenseSolverSummary sum = dense_.solve(window_.problem(), window_.variableGroups(), o);
    information_fresh_ = true;
    return sum.final_cost;
  }
  information_fresh_ = false;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  // Eigen's simplicial Cholesky: the window (a few hundred parameters) is far too small for
  // CHOLMOD's supernodal factorization, whose BLAS and OpenMP threads cost more than the
  // factorization itself (docs/rtk_ins.md, "Speed").
  so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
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

void RtkEstimator::addDoppler(const gnss::SdEpoch& sd, EpochState& s, const std::set<SatId>& skip) {
  std::set<SatId> seen = skip;
  const Eigen::Vector3d p = antenna(s);
  for (const SignalSd& x : sd.signals) {
    if (!std::isfinite(x.rover_doppler_hz) || x.rover_doppler_hz == 0.0 || seen.count(x.sat)) continue;
    seen.insert(x.sat);
    const Eigen::Vector3d u = (x.sat_pos_rover - p).normalized();
    const double sig = opt_.sigma_doppler_mps / std::max(std::sin(x.el), 0.1);
    auto* f = new DopplerFactor(u, x.sat_vel, x.sat_clock_drift_mps, -x.rover_doppler_hz * x.wavelength_m, sig);
    std::vector<double*> blocks = antennaBlocks(s, s.v);
    blocks.push_back(s.d);
    epoch_gnss_.push_back(window_.problem().AddResidualBlock(atAntenna(f, s, true), new ceres::HuberLoss(3.0), blocks));
  }
}

RtkEpochResult RtkEstimator::process(const gnss::ObsEpoch& rover, const gnss::ObsEpoch& base, double age_s,
                                     const Eigen::Vector3d& apriori,
                                     const std::optional<Eigen::Vector3d>& apriori_vel,
                                     std::optional<GpsTime> state_time) {
  const GpsTime ts = state_time.value_or(rover.time);
  RtkEpochResult out;
  out.time = ts;
  information_fresh_ = false;
  epoch_gnss_.clear();
  out.age_s = age_s;
  EpochState* prev = window_.latest();
  double dt = prev ? ts - prev->time : 0.0;
  Eigen::Vector3d p0 = apriori;
  std::optional<EpochState> predicted;  // inertial: the IMU state mechanized to this epoch
  bool far_from_spp = false;            // the prediction is already far from the SPP fix
  if (prev) {
    p0 = Eigen::Map<const Eigen::Vector3d>(prev->p) + dt * Eigen::Map<const Eigen::Vector3d>(prev->v);
    if (prev->inertial && dt > 0.0 && (predicted = predictState(*prev, ts))) p0 = antenna(*predicted);
    // A long gap, or a prediction far from the code solution for a while, means the window no
    // longer holds. One far SPP epoch is not enough: in a street canyon a single NLOS-ridden SPP
    // fix lands 100 m off, and restarting from it throws a good window away.
    const bool far = (p0 - apriori).norm() > opt_.reset_distance_m;
    far_from_spp = far;
    if (!far) far_since_.reset();
    else if (!far_since_) far_since_ = ts;
    // (1 ms of slack: RINEX epochs of 30 s data land a nanosecond or so past 30 s after parsing,
    // which restarted the window at every epoch with the 30 s default.)
    if (dt <= 0.0 || dt > opt_.max_gap_s + 1e-3 || (far && ts - *far_since_ >= opt_.reset_after_s)) {
      far_since_.reset();
      out.restarted = true;
      out.note = dt <= 0.0 ? "time not increasing: window reset"
                 : far     ? "prediction far from the SPP fix: window reset"
                           : "time gap: window reset";
      resetWindow();
      prev = nullptr;
      p0 = apriori;
      dt = 0.0;
      predicted.reset();
    }
  }
  rover_slips_.process(rover);
  if (base.time > last_base_time_) {  // a base epoch paired twice is tested once
    base_slips_.process(base);
    last_base_time_ = base.time;
  }
  const gnss::SdEpoch sd = gnss::singleDifferences(rover, base, age_s, nav_, base_pos_, p0, opt_.sd);
  updateArcs(sd, dt);

  EpochState& s = addState(ts, prev, dt, p0, predicted, apriori_vel);

  // rtk-ins: satellites whose code disagrees with the IMU prediction sit out this epoch (code and
  // phase: an NLOS path delays both). The prediction's sigma is the last epoch's position sigma,
  // floored for what the window does not model (wrong fixes, NLOS that got through).
  std::set<SatId> gated;
  if (predicted && opt_.innovation_gate_sigma > 0.0) {
    const double sig_p = std::max(opt_.innovation_gate_floor_m, last_pos_sigma_m_);
    gated = codeInnovationOutliers(
        sd, p0,
        [&](const SignalSd& x) { return std::sqrt(2.0 * cmp_.codeVariance(x.sat, x.band, x.el, x.cn0_dbhz)); }, sig_p,
        opt_.innovation_gate_sigma);
    out.rejected += static_cast<int>(gated.size());
    for (SatId sat : gated) out.rejections.push_back({Rejection::Kind::CodeGate, sat});
  }
  // rtk-ins: satellites whose range rate disagrees with the IMU-predicted velocity sit out too.
  // That is a reflection whose path length changes as the vehicle moves (innovation_gate.h);
  // its code, phase and Doppler all carry the NLOS path.
  std::set<SatId> doppler_gated;
  if (predicted && opt_.doppler_gate_sigma > 0.0) {
    doppler_gated = dopplerInnovationOutliers(
        sd, p0, antennaVelocity(*predicted),
        [&](const SignalSd& x) { return opt_.sigma_doppler_mps / std::max(std::sin(x.el), 0.1); },
        opt_.doppler_gate_floor_mps, opt_.doppler_gate_sigma);
    for (SatId sat : doppler_gated) {
      out.rejected += gated.insert(sat).second ? 1 : 0;
      out.rejections.push_back({Rejection::Kind::DopplerGate, sat});
    }
  }
  addDoppler(sd, s, doppler_gated);
  // Groups by system and band; the reference is the highest satellite.
  std::map<std::pair<int, char>, std::vector<const SignalSd*>> by_group;
  auto screen = [&](SatId sat) {
    if (gated.count(sat)) return std::numeric_limits<double>::infinity();
    const auto it = screen_.find(sat);
    return it == screen_.end() ? 1.0 : std::max(1.0, it->second);
  };
  for (const SignalSd& x : sd.signals)
    if (std::isfinite(screen(x.sat))) by_group[{gnss::systemIndex(x.sat.sys), x.band}].push_back(&x);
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
      cg.sigma_m.push_back(std::sqrt(2.0 * screen(x->sat) * cmp_.codeVariance(x->sat, x->band, x->el, x->cn0_dbhz)));
      pg.sigs.push_back(x);
      pg.sigma_m.push_back(std::sqrt(2.0 * cmp_.phaseVariance(x->sat, x->band, x->el, x->cn0_dbhz)));
      const AmbiguityKey k{x->sat, x->band, arcs_[{x->sat, x->band}].arc};
      Ambiguity& a = window_.ambiguity(k, (x->phase_m - x->code_m) / x->wavelength_m,
                                       opt_.amb_prior_sigma_m / x->wavelength_m);
      a.last_used = ts;
      ++a.epochs;
      pg.keys.push_back(k);
      pg.ambs.push_back(&a);
    }
    code_groups.push_back(std::move(cg));
    phase_groups.push_back(std::move(pg));
  }
  auto addCode = [&](CodeGroupRef& g) {
    g.factor = new DdCodeFactor(ddSatellites(g.sigs, g.sigma_m, false));
    g.id = window_.problem().AddResidualBlock(atAntenna(g.factor, s, false), nullptr, antennaBlocks(s, s.p));
    epoch_gnss_.push_back(g.id);
  };
  auto addPhase = [&](PhaseGroupRef& g) {
    g.factor = new DdPhaseFactor(ddSatellites(g.sigs, g.sigma_m, true));
    std::vector<double*> params = antennaBlocks(s, s.p);
    for (Ambiguity* a : g.ambs) params.push_back(a->value);
    g.id = window_.problem().AddResidualBlock(atAntenna(g.factor, s, false), nullptr, params);
    epoch_gnss_.push_back(g.id);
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
    const Eigen::Vector3d p = antenna(s);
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
    const SignalSd& bad = wphase ? *phase_groups[gi].sigs[si] : *code_groups[gi].sigs[si];
    out.rejections.push_back(
        {wphase ? Rejection::Kind::PhaseOutlier : Rejection::Kind::CodeOutlier, bad.sat, bad.band});
    if (wphase) {
      auto& pg = phase_groups[gi];
      dense_.removeResidualBlock(window_.problem(), pg.id);
      std::erase(epoch_gnss_, pg.id);
      ++arcs_[{pg.sigs[si]->sat, pg.sigs[si]->band}].arc;  // a phase outlier is treated as a slip
      pg.sigs.erase(pg.sigs.begin() + wi);
      pg.sigma_m.erase(pg.sigma_m.begin() + wi);
      pg.keys.erase(pg.keys.begin() + wi);
      pg.ambs.erase(pg.ambs.begin() + wi);
      pg.factor = nullptr;
      if (pg.sigs.size() >= 2) {
        addPhase(pg);
        dense_.addedResidualBlock(window_.problem(), pg.id);
      }
    } else {
      auto& cg = code_groups[gi];
      dense_.removeResidualBlock(window_.problem(), cg.id);
      std::erase(epoch_gnss_, cg.id);
      cg.sigs.erase(cg.sigs.begin() + wi);
      cg.sigma_m.erase(cg.sigma_m.begin() + wi);
      cg.factor = nullptr;
      if (cg.sigs.size() >= 2) {
        addCode(cg);
        dense_.addedResidualBlock(window_.problem(), cg.id);
      }
    }
    solve(5, /*reuse_linearization=*/true);
  }

  if (opt_.bias_monitor == "on" || (opt_.bias_monitor == "auto" && ins_)) checkBias(sd, s, doppler_gated, out);

  bool any_phase = false;
  for (const auto& g : phase_groups) any_phase |= g.factor != nullptr;
  bool any_code = false;
  for (const auto& g : code_groups) any_code |= g.factor != nullptr;
  out.valid = any_code || any_phase;
  out.pos = antenna(s);
  out.vel = Eigen::Map<const Eigen::Vector3d>(s.v);
  out.quality = any_phase ? 2 : 4;
  // A solve that lands far from both the prediction's neighbourhood and the SPP fix has been
  // carried off by a few bad observations (a handful of satellites, GDOP in the twenties): the
  // epoch gets no RTK solution (the pipeline writes SPP) and the window restarts.
  if (out.valid && !far_from_spp && (out.pos - apriori).norm() > opt_.reset_distance_m) {
    out.valid = false;
    out.note = "window solution left the SPP fix: window reset";
    out.restarted = true;
    resetWindow();
    return out;
  }
  // rtk-ins: an epoch whose GNSS pulls the IMU biases past their bounds (new satellites at a
  // street corner, most of them NLOS, bend attitude and accelerometer bias together) is dropped,
  // and the state rests on the IMU. Restarting the window instead would throw away the attitude
  // and re-align in the middle of the turn.
  bool dropped = false;
  if (out.valid && s.inertial && ins_->diverged(s)) {
    dropped = true;
    for (ceres::ResidualBlockId id : epoch_gnss_) dense_.removeResidualBlock(window_.problem(), id);
    epoch_gnss_.clear();
    out.rejected += static_cast<int>(sats.size());
    solve(10);
    out.valid = false;
    out.note = "GNSS of this epoch disagreed with the IMU: dropped";
  }
  if (out.valid) resolve(out, phase_groups);
  if (!dropped) last_pos_sigma_m_ = out.valid ? std::sqrt(std::max(0.0, out.pos_cov.trace())) : 1e9;
  if (s.inertial) {
    finishInertial(out, s);  // may reset the window
    return out;
  }
  if (ins_ && out.valid) antennaToBodyOrigin(out);
  window_.marginalizeOld();
  return out;
}

}  // namespace canyon::estimator
