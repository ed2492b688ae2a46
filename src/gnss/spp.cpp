// Single-point positioning of one epoch: builds corrected pseudoranges from the observations
// and the broadcast navigation data, solves with solveWls(), then the Doppler velocity.
//
// Weighting defaults, from the UrbanNav Hong Kong TST u-blox data (GPS + BDS, 485 epochs
// with ground truth; pseudorange errors at the true position relative to the clock of the
// >= 35 dB-Hz satellites):
//   C/N0 dB-Hz   >=40   35-40   30-35   25-30   20-25   15-20
//   median, m     0.0     0.0     1.8    11.6    21.2    26.2
//   P(e > 10 m)  0.02    0.02    0.26    0.52    0.68    0.72
//   P(e < -10 m) 0.01    0.02    0.06    0.05    0.01    0.02
// Horizontal RMS over all epochs: symmetric slope 10: 17.1 m; slope 5: 12.9 m; two-sided
// (5 positive, 10 negative): 10.4 m. Open-sky data are barely affected (high C/N0).
#include "gnss/spp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "gnss/atmosphere.h"
#include "gnss/spp_range_model.h"
#include "gnss/spp_velocity.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss {
namespace {

constexpr double kFreqL1 = 1575.42e6;
constexpr double kMinKnownRadius = 1e6;  // a linearisation point nearer the centre is "unknown"
constexpr double kRelineariseM = 30.0;   // re-evaluate elevations/atmosphere if moved more

double sq(double x) { return x * x; }

double systemFactor(System s) {
  if (s == System::GLO) return 1.5;
  if (s == System::SBS) return 3.0;
  return 1.0;
}

// 10^((ref - cn0) / slope); 1 without weighting, an unknown C/N0 or a slope <= 0.
double cn0Factor(const SppOptions& opt, double cn0, double slope_db) {
  if (!opt.cn0_weighting || !std::isfinite(cn0) || cn0 <= 0.0 || slope_db <= 0.0) return 1.0;
  return std::pow(10.0, (opt.cn0_ref_dbhz - cn0) / slope_db);
}

double elevationTerm(double el) {
  const double s = std::sin(std::max(el, 1.0 * kDeg));
  return 1.0 + 1.0 / (s * s);
}

// Position-dependent part of one satellite's model.
struct SatModel {
  AzEl azel;
  double iono = 0.0, tropo = 0.0, variance = 0.0, variance_neg = 0.0;
  bool masked = false;
};

struct Linearisation {
  std::vector<RangeMeasurement> meas;
  std::vector<size_t> prep_of_meas;  // measurement -> index in preps
  std::vector<SatModel> model;       // per prep
};

Linearisation linearise(const std::vector<SppSatellitePrep>& preps, const Eigen::Vector3d& lin,
                        bool known, GpsTime t, const NavData& nav, const SppOptions& opt) {
  Linearisation L;
  L.model.resize(preps.size());
  const Geodetic geo = known ? ecefToGeodetic(lin) : Geodetic{};
  for (size_t i = 0; i < preps.size(); ++i) {
    const SppSatellitePrep& p = preps[i];
    SatModel& m = L.model[i];
    double var_iono = 0.0, var_tropo = 0.0;
    if (known) {
      m.azel = azimuthElevation(lin, p.state.pos);
      if (m.azel.el < opt.elevation_mask_deg * kDeg) {
        m.masked = true;
        continue;
      }
      if (opt.use_iono) {
        m.iono = ionoDelay(nav, p.sat, p.freq_hz, t, geo, m.azel, var_iono);
      } else {
        var_iono = sq(5.0 * sq(kFreqL1 / p.freq_hz));
      }
      if (opt.use_tropo) {
        m.tropo = tropoDelay(t, geo, m.azel, opt.humidity);
        var_tropo = tropoVariance(m.azel.el);
      } else {
        var_tropo = sq(3.0);
      }
    } else {
      m.azel = AzEl{0.0, kPi / 2.0};  // unknown position: no mask, no atmosphere
    }
    const double base = sq(systemFactor(p.sat.sys) * opt.sigma_code_m) * elevationTerm(m.azel.el);
    const double model = sq(opt.sigma_code_bias_m) + std::max(p.state.variance_m2, 0.0) +
                         var_iono + var_tropo;
    m.variance = base * cn0Factor(opt, p.cn0_dbhz, opt.cn0_weight_slope_db) + model;
    if (opt.two_sided)
      m.variance_neg = base * cn0Factor(opt, p.cn0_dbhz, opt.cn0_negative_slope_db) + model;
    RangeMeasurement rm;
    rm.sat = p.sat;
    rm.sat_pos = p.state.pos;
    rm.pr_m = p.pr_sat_corr_m - m.iono - m.tropo;
    rm.variance_m2 = m.variance;
    rm.variance_neg_m2 = m.variance_neg;
    L.meas.push_back(rm);
    L.prep_of_meas.push_back(i);
  }
  return L;
}

bool plausiblePrior(const std::optional<Eigen::Vector3d>& prior) {
  if (!prior || !prior->allFinite()) return false;
  const double r = prior->norm();
  return r > 6.2e6 && r < 6.5e6;
}

void solveVelocityInto(SppSolution& sol, const std::vector<SppSatellitePrep>& preps,
                       const std::vector<size_t>& sat_of_prep, const Linearisation& L,
                       const SppOptions& opt) {
  std::vector<RangeRateMeasurement> rr;
  std::vector<size_t> prep_of_rr;
  for (size_t i = 0; i < preps.size(); ++i) {
    const SppSatellitePrep& p = preps[i];
    if (L.model[i].masked || !std::isfinite(p.sig->doppler_hz)) continue;
    RangeRateMeasurement m;
    m.sat = p.sat;
    m.sat_pos = p.state.pos;
    m.sat_vel = p.state.vel;
    m.sat_clock_drift = p.state.clock_drift;
    m.range_rate_mps = -kSpeedOfLight / p.freq_hz * p.sig->doppler_hz;
    m.variance = sq(opt.sigma_doppler_mps) * elevationTerm(L.model[i].azel.el) *
                 cn0Factor(opt, p.cn0_dbhz, 10.0);
    rr.push_back(m);
    prep_of_rr.push_back(i);
  }
  VelocityOptions vopt;
  vopt.fde = opt.raim_fde;
  vopt.pfa = opt.raim_pfa;
  vopt.max_exclusions = opt.raim_max_exclusions;
  const VelocityResult v = solveVelocity(rr, sol.pos, vopt);
  if (!v.valid || v.vel.norm() > opt.max_speed_mps) return;
  sol.vel = v.vel;
  sol.vel_cov = v.cov.topLeftCorner<3, 3>();
  sol.clock_drift_mps = v.clock_drift_mps;
  sol.has_velocity = true;
  for (size_t j = 0; j < rr.size(); ++j) {
    SppSatellite& s = sol.sats[sat_of_prep[prep_of_rr[j]]];
    s.doppler_residual_mps = v.residual_mps[j];
    s.used_for_velocity = v.used[j];
  }
}

}  // namespace

SppSolution solveSpp(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                     const std::optional<Eigen::Vector3d>& prior) {
  SppPrior p;
  p.pos = prior;
  return solveSpp(epoch, nav, opt, p);
}

SppSolution solveSpp(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                     const SppPrior& prior) {
  SppSolution sol;
  sol.time = epoch.time;

  // Satellite part of each pseudorange (independent of the receiver position).
  std::vector<SppSatellitePrep> preps;
  std::vector<size_t> sat_of_prep;
  for (const SatObs& so : epoch.sats) {
    SppSatellite s;
    s.sat = so.sat;
    if ((opt.systems_mask & (1u << systemIndex(so.sat.sys))) == 0) {
      s.note = "system not selected";
      sol.sats.push_back(s);
      continue;
    }
    std::string why;
    auto p = prepareSatellite(so, epoch.time, nav, &why);
    if (!p) {
      s.note = why;
      sol.sats.push_back(s);
      continue;
    }
    s.band = p->sig->band;
    s.attr = p->sig->attr;
    s.cn0_dbhz = std::isfinite(p->cn0_dbhz) ? p->cn0_dbhz : 0.0;
    if (opt.cn0_mask_dbhz > 0.0 && std::isfinite(p->cn0_dbhz) && p->cn0_dbhz < opt.cn0_mask_dbhz) {
      s.note = "below C/N0 mask";
      sol.sats.push_back(s);
      continue;
    }
    preps.push_back(*p);
    sat_of_prep.push_back(sol.sats.size());
    sol.sats.push_back(s);
  }

  WlsOptions wopt;
  wopt.max_iterations = opt.max_iterations;
  wopt.raim_fde = opt.raim_fde;
  wopt.raim_pfa = opt.raim_pfa;
  wopt.raim_max_exclusions = opt.raim_max_exclusions;
  wopt.robust = opt.robust;
  wopt.robust_k0 = opt.robust_k0;
  wopt.robust_k1 = opt.robust_k1;
  wopt.robust_negative_factor = opt.robust_negative_factor;
  wopt.consensus = opt.consensus;
  wopt.consensus_threshold = opt.consensus_threshold;
  wopt.max_gdop = opt.max_gdop;

  // Outer loop: elevations, masks, atmosphere and weights at the linearisation point, the core
  // solve, and again from its result until it moves less than kRelineariseM. From the Earth
  // centre the first pass is a plain fit of all satellites without corrections.
  const bool have_prior = plausiblePrior(prior.pos);
  Eigen::Vector3d lin = have_prior ? *prior.pos : Eigen::Vector3d::Zero();
  const ClockPrior* clocks = prior.clocks.any() ? &prior.clocks : nullptr;
  bool known = have_prior;
  bool tried_centre = !have_prior;
  Linearisation L;
  WlsResult res;
  for (int pass = 0; pass < 6; ++pass) {
    L = linearise(preps, lin, known, epoch.time, nav, opt);
    WlsOptions w = wopt;
    if (!known) {
      w.raim_fde = false;
      w.robust = false;
      w.max_gdop = std::numeric_limits<double>::infinity();
    }
    res = solveWls(L.meas, w, lin, clocks);
    if (!res.valid && !tried_centre) {  // a poor prior: start again from the Earth centre
      lin = Eigen::Vector3d::Zero();
      known = false;
      tried_centre = true;
      continue;
    }
    if (!res.valid) break;
    const bool settled = known && (res.pos - lin).norm() < kRelineariseM;
    lin = res.pos;
    known = lin.norm() > kMinKnownRadius;
    if (settled) break;
  }

  // Per-satellite report.
  for (size_t i = 0; i < preps.size(); ++i) {
    SppSatellite& s = sol.sats[sat_of_prep[i]];
    const SatModel& m = L.model[i];
    s.az = m.azel.az;
    s.el = m.azel.el;
    s.iono_m = m.iono;
    s.tropo_m = m.tropo;
    s.variance_m2 = m.variance;
    if (m.masked) s.note = "below elevation mask";
  }
  for (size_t j = 0; j < L.meas.size() && j < res.residual_m.size(); ++j) {
    SppSatellite& s = sol.sats[sat_of_prep[L.prep_of_meas[j]]];
    s.residual_m = res.residual_m[j];
    s.weight = res.weight[j];
    s.used = res.used[j];
    s.excluded_by_raim = res.excluded[j];
    if (s.excluded_by_raim) s.note = "excluded (RAIM / robust)";
  }
  sol.pos = res.pos;
  if (!res.valid) {
    sol.reason = res.reason.empty() ? "no solution" : res.reason;
    if (preps.size() < 4) sol.reason = fmt::format("too few satellites: {}", preps.size());
    return sol;
  }
  sol.pos_cov = res.pos_cov;
  sol.clock_m = res.clock_m;
  for (int s = 0; s < kNumSystems; ++s) sol.clock_valid[s] = res.clock_valid[static_cast<size_t>(s)];
  sol.gdop = res.dops.gdop;
  sol.pdop = res.dops.pdop;
  sol.hdop = res.dops.hdop;
  sol.vdop = res.dops.vdop;
  sol.tdop = res.dops.tdop;
  sol.num_used = res.num_used;
  sol.num_excluded = res.num_excluded;
  sol.dof = res.dof;
  sol.chi2 = res.chi2;
  sol.chi2_threshold = res.chi2_threshold;
  sol.consistent = res.consistent;
  sol.clock_constraints = res.num_constraints;

  const double h = ecefToGeodetic(sol.pos).h;
  if (h < opt.min_height_m || h > opt.max_height_m) {
    sol.reason = fmt::format("height {:.0f} m outside [{:.0f}, {:.0f}]", h, opt.min_height_m,
                             opt.max_height_m);
    return sol;
  }
  const double sigma3d = std::sqrt(std::max(sol.pos_cov.trace(), 0.0));
  if (opt.max_position_sigma_m > 0.0 && !(sigma3d <= opt.max_position_sigma_m)) {
    sol.reason = fmt::format("position sigma {:.1f} m above {:.1f}", sigma3d,
                             opt.max_position_sigma_m);
    return sol;
  }
  if (opt.reject_inconsistent && !sol.consistent) {
    sol.reason = fmt::format("chi-square test failed: {:.1f} > {:.1f} (dof {})", sol.chi2,
                             sol.chi2_threshold, sol.dof);
    return sol;
  }
  sol.valid = true;
  if (opt.doppler_velocity) solveVelocityInto(sol, preps, sat_of_prep, L, opt);
  return sol;
}

}  // namespace canyon::gnss
