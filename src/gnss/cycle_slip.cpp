#include "gnss/cycle_slip.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "common/geodesy.h"

namespace canyon::gnss {
namespace {

bool valid(double v) { return std::isfinite(v) && v != 0.0; }  // RINEX blanks read as NaN or 0

double medianOf(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

/// No usable time difference to the previous epoch of this signal.
bool noContinuity(uint32_t r) { return (r & (kSlipNewSignal | kSlipGap | kSlipEpochFlag)) != 0; }

/// Phase-noise scale sqrt(10^((ref - cn0) / 10)) below the reference C/N0 (PLL thermal noise
/// sigma ~ 1 / sqrt(C/N0)); 1 at or above it, or without a C/N0.
double cn0Factor(const CycleSlipOptions& opt, double cn0_dbhz) {
  if (!(opt.cn0_ref_dbhz > 0.0) || !std::isfinite(cn0_dbhz) || cn0_dbhz <= 0.0 || cn0_dbhz >= opt.cn0_ref_dbhz)
    return 1.0;
  return std::sqrt(std::pow(10.0, (opt.cn0_ref_dbhz - cn0_dbhz) / 10.0));
}

double maxAbs(double current, double v) {
  return std::isfinite(current) ? std::max(current, std::abs(v)) : std::abs(v);
}

}  // namespace

std::string slipReasonString(uint32_t reasons) {
  static const std::pair<uint32_t, const char*> kNames[] = {
      {kSlipNewSignal, "new"},   {kSlipLli, "lli"},      {kSlipHalfCycle, "half-cycle"},
      {kSlipGap, "gap"},         {kSlipEpochFlag, "epoch-flag"}, {kSlipGeometryFree, "gf"},
      {kSlipMelbourneWubbena, "mw"}, {kSlipDoppler, "doppler"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if (!(reasons & bit)) continue;
    if (!out.empty()) out += '+';
    out += name;
  }
  return out.empty() ? "none" : out;
}

int SlipReport::slipCount() const {
  return static_cast<int>(std::count_if(signals.begin(), signals.end(),
                                        [](const SignalSlip& s) { return s.slipped(); }));
}

std::vector<SignalKey> SlipReport::newArcs() const {
  std::vector<SignalKey> out;
  for (const SignalSlip& s : signals)
    if (s.newArc()) out.push_back(s.key());
  return out;
}

const SignalSlip* SlipReport::find(SatId sat, char band, char attr) const {
  for (const SignalSlip& s : signals)
    if (s.sat == sat && s.band == band && s.attr == attr) return &s;
  return nullptr;
}

double dopplerPhaseResidual(double phase1_cyc, double phase2_cyc, double doppler1_hz,
                            double doppler2_hz, double dt_s) {
  if (!valid(phase1_cyc) || !valid(phase2_cyc) || !(dt_s > 0.0)) return kNaN;
  double d;  // mean Doppler over the interval (trapezoid), or the one available
  if (std::isfinite(doppler1_hz) && std::isfinite(doppler2_hz)) d = 0.5 * (doppler1_hz + doppler2_hz);
  else if (std::isfinite(doppler2_hz)) d = doppler2_hz;
  else if (std::isfinite(doppler1_hz)) d = doppler1_hz;
  else return kNaN;
  return (phase2_cyc - phase1_cyc) + d * dt_s;  // dPhi = -D dt for a continuous phase
}

double geometryFree(double phase_a_cyc, double lambda_a_m, double phase_b_cyc, double lambda_b_m) {
  return lambda_a_m * phase_a_cyc - lambda_b_m * phase_b_cyc;
}

double melbourneWubbena(double phase_a_cyc, double phase_b_cyc, double code_a_m, double code_b_m,
                        double f_a_hz, double f_b_hz) {
  const double lambda_w = kSpeedOfLight / (f_a_hz - f_b_hz);
  return (phase_a_cyc - phase_b_cyc) - (f_a_hz * code_a_m + f_b_hz * code_b_m) / ((f_a_hz + f_b_hz) * lambda_w);
}

CycleSlipDetector::CycleSlipDetector(CycleSlipOptions opt, std::map<int, int> glonass_channels)
    : opt_(opt), glonass_channels_(std::move(glonass_channels)) {}

void CycleSlipDetector::reset() {
  signals_.clear();
  pairs_.clear();
}

int CycleSlipDetector::arcId(SatId sat, char band, char attr) const {
  const auto it = signals_.find(SignalKey{sat, band, attr});
  return it == signals_.end() ? -1 : it->second.arc;
}

SlipReport CycleSlipDetector::process(const ObsEpoch& epoch) {
  SlipReport report;
  report.time = epoch.time;
  obs_.clear();
  pending_.clear();
  singleSignalTests(epoch, report);
  if (opt_.use_doppler) dopplerTest(epoch, report);
  if (opt_.use_gf || opt_.use_mw) pairTests(epoch, report);
  commit(epoch, report);
  return report;
}

void CycleSlipDetector::singleSignalTests(const ObsEpoch& epoch, SlipReport& report) {
  for (const SatObs& sat : epoch.sats) {
    for (const SignalObs& o : sat.signals) {
      if (!valid(o.phase_cyc)) continue;
      SignalSlip s;
      s.sat = sat.sat;
      s.band = o.band;
      s.attr = o.attr;
      s.half_cycle = (o.lli & 2u) != 0;
      const auto it = signals_.find(s.key());
      if (it == signals_.end()) {
        s.reasons = kSlipNewSignal;
      } else {
        const SignalState& st = it->second;
        s.arc = st.arc;
        const double dt = epoch.time - st.last_time;
        if (!(dt > 0.0) || dt > opt_.max_gap_s) s.reasons |= kSlipGap;
        if (opt_.use_lli && (o.lli & 1u)) s.reasons |= kSlipLli;
        if (opt_.use_half_cycle && s.half_cycle != st.half_cycle) s.reasons |= kSlipHalfCycle;
        if (epoch.flag == 1) s.reasons |= kSlipEpochFlag;
      }
      report.signals.push_back(s);
      obs_.push_back(&o);
    }
  }
}

void CycleSlipDetector::dopplerTest(const ObsEpoch& epoch, SlipReport& report) {
  struct Cand {
    size_t idx;
    double r_cyc, lambda, dt;
  };
  std::vector<Cand> cands;
  for (size_t i = 0; i < report.signals.size(); ++i) {
    const SignalSlip& s = report.signals[i];
    if (noContinuity(s.reasons)) continue;
    const SignalState& st = signals_.at(s.key());
    const double dt = epoch.time - st.last_time;
    const double r = dopplerPhaseResidual(st.phase, obs_[i]->phase_cyc, st.doppler,
                                          obs_[i]->doppler_hz, dt);
    const double lambda = signalWavelength(s.sat, s.band, glonass_channels_);
    if (std::isfinite(r) && std::isfinite(lambda)) cands.push_back({i, r, lambda, dt});
  }
  double common_m = 0.0;  // receiver clock jump, m
  if (opt_.dop_remove_common && cands.size() >= 3) {
    std::vector<double> rm;
    for (const Cand& c : cands) rm.push_back(c.r_cyc * c.lambda);
    common_m = medianOf(std::move(rm));
  }
  for (const Cand& c : cands) {
    SignalSlip& s = report.signals[c.idx];
    s.doppler_residual_cyc = c.r_cyc - common_m / c.lambda;
    const double thr = opt_.dop_threshold_cyc * cn0Factor(opt_, obs_[c.idx]->cn0_dbhz) +
                       opt_.dop_rate_cyc_s * c.dt +
                       opt_.dop_jerk_m_s3 * c.dt * c.dt * c.dt / (12.0 * c.lambda);
    if (std::abs(s.doppler_residual_cyc) > thr) s.reasons |= kSlipDoppler;
  }
}

void CycleSlipDetector::pairTests(const ObsEpoch& epoch, SlipReport& report) {
  struct Tested {
    size_t a, b;
    uint32_t bits;  // kSlipGeometryFree / kSlipMelbourneWubbena if the pair jumped
  };
  size_t begin = 0;
  while (begin < report.signals.size()) {
    size_t end = begin;  // signals of one satellite are contiguous in the report
    while (end < report.signals.size() && report.signals[end].sat == report.signals[begin].sat) ++end;
    const size_t a = begin;  // the satellite's first signal with phase pairs with the others
    SignalSlip& sa = report.signals[a];
    const double la = signalWavelength(sa.sat, sa.band, glonass_channels_);
    std::vector<Tested> tested;
    for (size_t b = a + 1; b < end && std::isfinite(la); ++b) {
      SignalSlip& sb = report.signals[b];
      if (sb.band == sa.band) continue;
      const double lb = signalWavelength(sb.sat, sb.band, glonass_channels_);
      if (!std::isfinite(lb)) continue;
      Pending p{{sa.key(), sb.key()}, a, b, kNaN, kNaN};
      p.gf = geometryFree(obs_[a]->phase_cyc, la, obs_[b]->phase_cyc, lb);
      if (valid(obs_[a]->code_m) && valid(obs_[b]->code_m)) {
        p.mw = melbourneWubbena(obs_[a]->phase_cyc, obs_[b]->phase_cyc, obs_[a]->code_m,
                                obs_[b]->code_m, kSpeedOfLight / la, kSpeedOfLight / lb);
      }
      pending_.push_back(p);
      const auto it = pairs_.find(p.key);
      if (it == pairs_.end() || noContinuity(sa.reasons) || noContinuity(sb.reasons)) continue;
      const PairState& ps = it->second;
      if (ps.arc_a != sa.arc || ps.arc_b != sb.arc) continue;  // one of them restarted since
      const double dt = epoch.time - ps.last_time;
      const double noise = std::max(cn0Factor(opt_, obs_[a]->cn0_dbhz), cn0Factor(opt_, obs_[b]->cn0_dbhz));
      Tested t{a, b, 0};
      if (opt_.use_gf && std::isfinite(ps.gf)) {
        const double jump = p.gf - ps.gf;
        sa.gf_jump_m = maxAbs(sa.gf_jump_m, jump);
        sb.gf_jump_m = maxAbs(sb.gf_jump_m, jump);
        if (std::abs(jump) > opt_.gf_threshold_m * noise + opt_.gf_rate_m_s * dt)
          t.bits |= kSlipGeometryFree;
      }
      if (opt_.use_mw && std::isfinite(p.mw) && ps.mw_n >= std::max(opt_.mw_min_epochs, 2)) {
        const double n = ps.mw_n;
        const double sigma = std::sqrt(ps.mw_m2 / (n - 1.0) * (1.0 + 1.0 / n));
        const double dev = p.mw - ps.mw_mean;
        sa.mw_jump_cyc = maxAbs(sa.mw_jump_cyc, dev);
        sb.mw_jump_cyc = maxAbs(sb.mw_jump_cyc, dev);
        if (std::abs(dev) > opt_.mw_k_sigma * sigma + opt_.mw_floor_cyc) t.bits |= kSlipMelbourneWubbena;
      }
      tested.push_back(t);
    }
    // Attribution: a jump already explained by a single-signal detection (LLI, half cycle,
    // Doppler) of one of the two goes to that one. Otherwise, with two or more pairs the first
    // signal is blamed if all its pairs jumped, else the other; with one pair, both.
    constexpr uint32_t kExplained = kSlipLli | kSlipHalfCycle | kSlipDoppler;
    const auto jumped = std::count_if(tested.begin(), tested.end(), [](const Tested& t) { return t.bits != 0; });
    for (const Tested& t : tested) {
      if (t.bits == 0) continue;
      SignalSlip& x = report.signals[t.a];
      SignalSlip& y = report.signals[t.b];
      const bool ex = (x.reasons & kExplained) != 0, ey = (y.reasons & kExplained) != 0;
      if (ex || ey) {
        if (ex) x.reasons |= t.bits;
        if (ey) y.reasons |= t.bits;
      } else if (tested.size() >= 2) {
        (jumped == static_cast<std::ptrdiff_t>(tested.size()) ? x : y).reasons |= t.bits;
      } else {
        x.reasons |= t.bits;
        y.reasons |= t.bits;
      }
    }
    begin = end;
  }
}

void CycleSlipDetector::commit(const ObsEpoch& epoch, SlipReport& report) {
  for (size_t i = 0; i < report.signals.size(); ++i) {
    SignalSlip& s = report.signals[i];
    if (s.slipped()) ++s.arc;
    signals_[s.key()] = {s.arc, epoch.time, obs_[i]->phase_cyc, obs_[i]->doppler_hz, s.half_cycle};
  }
  for (const Pending& p : pending_) {
    const SignalSlip& sa = report.signals[p.a];
    const SignalSlip& sb = report.signals[p.b];
    PairState& ps = pairs_[p.key];
    if (ps.arc_a != sa.arc || ps.arc_b != sb.arc || sa.newArc() || sb.newArc()) {
      ps = PairState{};  // a new arc on either signal restarts the pair's statistics
      ps.arc_a = sa.arc;
      ps.arc_b = sb.arc;
    }
    ps.gf = p.gf;
    ps.last_time = epoch.time;
    if (std::isfinite(p.mw)) {  // Welford update of the running mean and sum of squares
      ++ps.mw_n;
      const double d = p.mw - ps.mw_mean;
      ps.mw_mean += d / ps.mw_n;
      ps.mw_m2 += d * (p.mw - ps.mw_mean);
    }
  }
}

}  // namespace canyon::gnss
