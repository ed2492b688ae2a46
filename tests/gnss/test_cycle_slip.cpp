// Cycle-slip detection on synthetic dual- and single-frequency series, the RINEX Doppler/phase
// sign on real data, and code-minus-phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "gnss/cmp.h"
#include "gnss/cycle_slip.h"
#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

const double kL1 = kSpeedOfLight / 1575.42e6;
const double kL2 = kSpeedOfLight / 1227.60e6;
const double kL5 = kSpeedOfLight / 1176.45e6;
const double kGamma = (kL2 * kL2) / (kL1 * kL1);

/// A GPS satellite seen by a static receiver: range rho0 + v t + a t^2 / 2 + receiver clock,
/// L1 ionospheric delay I0 + Idot t, integer ambiguities; white noise on code, phase, Doppler.
struct SynthSat {
  SatId sat;
  double rho0, v, acc, iono0, iono_rate;
  double n1, n2;  // ambiguities, cycles (slips add to them)
  double n5 = 0;
};

struct SynthNoise {
  double code_m = 0.3, phase_m = 0.002, doppler_hz = 0.05;
};

class Synth {
 public:
  /// n_freq: 1 (L1C), 2 (+ L2W), 3 (+ L5Q).
  Synth(int n_sats, uint32_t seed, int n_freq = 2) : rng_(seed), n_freq_(n_freq) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < n_sats; ++i) {
      sats_.push_back({SatId{System::GPS, static_cast<uint8_t>(i + 1)}, 2.2e7 + 2e6 * u(rng_),
                       700.0 * u(rng_), 0.1 * u(rng_), 3.0 + u(rng_), 5e-4 * u(rng_),
                       std::round(1e6 * u(rng_)), std::round(1e6 * u(rng_))});
    }
  }
  std::vector<SynthSat>& sats() { return sats_; }
  SynthNoise noise;
  double clock_jump_m = 0.0;  ///< receiver clock jump so far (phase and code, not Doppler)

  ObsEpoch epoch(double t) {
    std::normal_distribution<double> g;
    ObsEpoch e;
    e.time = GpsTime::fromWeekTow(2320, 100000.0 + t);
    const double clk = 30.0 * t + clock_jump_m;  // receiver clock drift 100 ns/s, m
    for (const SynthSat& s : sats_) {
      const double rho = s.rho0 + s.v * t + 0.5 * s.acc * t * t + clk;
      const double rate = s.v + s.acc * t + 30.0;
      SatObs so;
      so.sat = s.sat;
      for (int f = 0; f < n_freq_; ++f) {
        const double lam = f == 0 ? kL1 : (f == 1 ? kL2 : kL5);
        const double mu = (lam * lam) / (kL1 * kL1);  // ionospheric delay relative to L1
        const double iono = mu * (s.iono0 + s.iono_rate * t);
        SignalObs o;
        o.band = "125"[f];
        o.attr = "CWQ"[f];
        o.code_m = rho + iono + noise.code_m * g(rng_);
        o.phase_cyc = (rho - iono + noise.phase_m * g(rng_)) / lam + (f == 0 ? s.n1 : (f == 1 ? s.n2 : s.n5));
        o.doppler_hz = -(rate - mu * s.iono_rate) / lam + noise.doppler_hz * g(rng_);
        so.signals.push_back(o);
      }
      e.sats.push_back(so);
    }
    return e;
  }

 private:
  std::mt19937 rng_;
  int n_freq_;
  std::vector<SynthSat> sats_;
};

/// Runs t = 0..n-1 s through a detector, applying `inject` before each epoch is built.
template <typename Inject>
std::vector<SlipReport> run(Synth& s, CycleSlipDetector& det, int n, Inject inject,
                            const std::vector<int>& skip = {}) {
  std::vector<SlipReport> out;
  for (int t = 0; t < n; ++t) {
    inject(t);
    if (std::find(skip.begin(), skip.end(), t) != skip.end()) continue;
    out.push_back(det.process(s.epoch(t)));
  }
  return out;
}

int countSlips(const std::vector<SlipReport>& reps) {
  int n = 0;
  for (const SlipReport& r : reps) n += r.slipCount();
  return n;
}

TEST(CycleSlip, CombinationsAndResidual) {
  EXPECT_NEAR(geometryFree(10.0, 0.2, 5.0, 0.3), 0.5, 1e-12);
  const double f1 = 1575.42e6, f2 = 1227.60e6;
  // Geometry only: the MW combination is the wide-lane ambiguity.
  const double rho = 2.2e7;
  EXPECT_NEAR(melbourneWubbena(rho / kL1 + 7, rho / kL2 + 3, rho, rho, f1, f2), 4.0, 1e-6);
  EXPECT_NEAR(dopplerPhaseResidual(100.0, 90.0, 10.0, 10.0, 1.0), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(dopplerPhaseResidual(100.0, 90.0, kNaN, kNaN, 1.0)));
  EXPECT_EQ(slipReasonString(kSlipLli | kSlipGeometryFree), "lli+gf");
  EXPECT_EQ(slipReasonString(kSlipNone), "none");
}

TEST(CycleSlip, NoFalseAlarmsOnCleanNoisySeries) {
  int slips = 0, signals = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    Synth s(8, seed);
    CycleSlipDetector det;
    const auto reps = run(s, det, 600, [](int) {});
    slips += countSlips(reps);
    for (const auto& r : reps) signals += static_cast<int>(r.signals.size());
  }
  EXPECT_EQ(slips, 0) << "over " << signals << " signal epochs";
}

TEST(CycleSlip, NoFalseAlarmsSingleFrequency) {
  int slips = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    Synth s(8, 100 + seed, 1);
    CycleSlipDetector det;
    slips += countSlips(run(s, det, 600, [](int) {}));
  }
  EXPECT_EQ(slips, 0);
}

struct SlipCase {
  double d1, d2;  // cycles on L1, L2
  uint32_t expect;  // reason bits that must be set (at least one of them)
};

TEST(CycleSlip, DetectsInjectedDualFrequencySlips) {
  const SlipCase cases[] = {
      {1, 0, kSlipGeometryFree},          // L1 only: GF 19 cm
      {0, 1, kSlipGeometryFree},          // L2 only: GF 24 cm
      {1, 1, kSlipGeometryFree | kSlipDoppler},  // GF 5.4 cm, MW blind
      {-1, -1, kSlipGeometryFree | kSlipDoppler},
      {9, 7, kSlipMelbourneWubbena | kSlipDoppler},  // GF 4.7 mm: blind; MW 2 cycles
      {77, 60, kSlipMelbourneWubbena | kSlipDoppler},  // GF 0: MW 17 cycles
      {5, 4, kSlipMelbourneWubbena | kSlipDoppler | kSlipGeometryFree},
  };
  for (const SlipCase& c : cases) {
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      Synth s(6, seed);
      CycleSlipDetector det;
      const int t_slip = 100 + static_cast<int>(seed);
      const auto reps = run(s, det, 200, [&](int t) {
        if (t == t_slip) {
          s.sats()[2].n1 += c.d1;
          s.sats()[2].n2 += c.d2;
        }
      });
      for (int t = 0; t < 200; ++t) {
        const SlipReport& r = reps[static_cast<size_t>(t)];
        const SignalSlip* l1 = r.find(s.sats()[2].sat, '1', 'C');
        ASSERT_NE(l1, nullptr);
        if (t == t_slip) {
          EXPECT_TRUE(l1->slipped()) << c.d1 << "," << c.d2 << " seed " << seed;
          EXPECT_NE(l1->reasons & c.expect, 0u)
              << c.d1 << "," << c.d2 << ": " << slipReasonString(l1->reasons);
          EXPECT_EQ(r.slipCount(), 2) << "only the two signals of the slipped satellite";
        } else {
          EXPECT_EQ(r.slipCount(), 0) << "t " << t << " case " << c.d1 << "," << c.d2;
        }
      }
      EXPECT_EQ(det.arcId(s.sats()[2].sat, '1', 'C'), 1);
      EXPECT_EQ(det.arcId(s.sats()[2].sat, '2', 'W'), 1);
      EXPECT_EQ(det.arcId(s.sats()[0].sat, '1', 'C'), 0);
    }
  }
}

TEST(CycleSlip, AttributionToTheSlippedSignal) {
  // L2 slips by one cycle and its LLI says so: the GF jump is L2's, L1 stays on its arc.
  {
    Synth s(5, 21);
    CycleSlipDetector det;
    for (int t = 0; t < 30; ++t) det.process(s.epoch(t));
    s.sats()[1].n2 += 1;
    ObsEpoch e = s.epoch(30);
    e.sats[1].signals[1].lli = 1;
    const SlipReport r = det.process(e);
    EXPECT_EQ(r.slipCount(), 1);
    EXPECT_EQ(r.find(e.sats[1].sat, '2', 'W')->reasons, kSlipLli | kSlipGeometryFree);
    EXPECT_FALSE(r.find(e.sats[1].sat, '1', 'C')->slipped());
  }
  // Three frequencies: the slipped signal is told apart by which pairs jump.
  for (int which : {0, 1, 2}) {
    Synth s(5, 22, 3);
    CycleSlipDetector det;
    for (int t = 0; t < 30; ++t) det.process(s.epoch(t));
    (which == 0 ? s.sats()[3].n1 : which == 1 ? s.sats()[3].n2 : s.sats()[3].n5) += 1;
    const ObsEpoch e = s.epoch(30);
    const SlipReport r = det.process(e);
    EXPECT_EQ(r.slipCount(), 1) << "slip on band " << "125"[which];
    const SignalSlip* x = r.find(e.sats[3].sat, "125"[which], "CWQ"[which]);
    ASSERT_NE(x, nullptr);
    EXPECT_TRUE(x->slipped());
  }
}

TEST(CycleSlip, SingleFrequencyDoppler) {
  // Defaults catch a few cycles with one frequency; tightened thresholds catch one cycle when
  // the Doppler is clean.
  for (double slip : {3.0, -3.0}) {
    Synth s(6, 7, 1);
    CycleSlipDetector det;
    const auto reps = run(s, det, 100, [&](int t) { if (t == 50) s.sats()[1].n1 += slip; });
    EXPECT_EQ(countSlips(reps), 1);
    EXPECT_EQ(reps[50].find(s.sats()[1].sat, '1', 'C')->reasons, kSlipDoppler);
  }
  CycleSlipOptions tight;
  tight.dop_threshold_cyc = 0.4;
  tight.dop_rate_cyc_s = 0.0;
  tight.dop_jerk_m_s3 = 0.0;
  Synth s(6, 8, 1);
  s.noise.doppler_hz = 0.02;
  CycleSlipDetector det(tight);
  const auto reps = run(s, det, 100, [&](int t) { if (t == 60) s.sats()[3].n1 += 1; });
  EXPECT_EQ(countSlips(reps), 1);
  EXPECT_TRUE(reps[60].find(s.sats()[3].sat, '1', 'C')->slipped());
}

TEST(CycleSlip, SlipsDuringGaps) {
  // 10 s without data (below max_gap): a one-cycle slip on L1 in the gap is found by GF with the
  // threshold grown to 5 cm; without a slip the gap passes.
  for (double d1 : {0.0, 1.0}) {
    Synth s(5, 11);
    CycleSlipDetector det;
    std::vector<int> gap;
    for (int t = 40; t < 50; ++t) gap.push_back(t);
    const auto reps = run(s, det, 80, [&](int t) { if (t == 45) s.sats()[0].n1 += d1; }, gap);
    const SlipReport& after = reps[40];  // t = 50
    ASSERT_EQ(after.time - reps[39].time, 11.0);
    EXPECT_EQ(countSlips(reps), d1 == 0.0 ? 0 : 2);
    if (d1 != 0.0) {
      EXPECT_NE(after.find(s.sats()[0].sat, '1', 'C')->reasons & kSlipGeometryFree, 0u);
    }
  }
  // A gap longer than max_gap starts new arcs on every signal.
  Synth s(5, 12);
  CycleSlipDetector det;
  std::vector<int> gap;
  for (int t = 40; t < 80; ++t) gap.push_back(t);
  const auto reps = run(s, det, 100, [](int) {}, gap);
  for (const SignalSlip& x : reps[40].signals) {
    EXPECT_EQ(x.reasons, kSlipGap);
    EXPECT_EQ(x.arc, 1);
  }
  EXPECT_EQ(countSlips(reps), 10);
}

TEST(CycleSlip, SignalMissingForAFewEpochs) {
  // L2 drops out of one satellite for 5 s: its return is no slip, and the L1 arc is untouched.
  Synth s(4, 13);
  CycleSlipDetector det;
  int slips = 0;
  for (int t = 0; t < 60; ++t) {
    ObsEpoch e = s.epoch(t);
    if (t >= 20 && t < 25) e.sats[1].signals.pop_back();
    slips += det.process(e).slipCount();
  }
  EXPECT_EQ(slips, 0);
}

TEST(CycleSlip, LliHalfCycleAndEpochFlag) {
  Synth s(4, 14);
  CycleSlipDetector det;
  SlipReport first = det.process(s.epoch(0));
  for (const SignalSlip& x : first.signals) EXPECT_EQ(x.reasons, kSlipNewSignal);
  EXPECT_EQ(first.slipCount(), 0);
  for (int t = 1; t < 10; ++t) det.process(s.epoch(t));
  ObsEpoch e = s.epoch(10);
  e.sats[0].signals[0].lli = 1;
  e.sats[1].signals[1].lli = 2;  // half-cycle ambiguity appears
  SlipReport r = det.process(e);
  EXPECT_NE(r.find(e.sats[0].sat, '1', 'C')->reasons & kSlipLli, 0u);
  EXPECT_EQ(r.find(e.sats[1].sat, '2', 'W')->reasons, kSlipHalfCycle);
  EXPECT_TRUE(r.find(e.sats[1].sat, '2', 'W')->half_cycle);
  e = s.epoch(11);
  e.sats[1].signals[1].lli = 2;  // still set: no new slip
  r = det.process(e);
  EXPECT_EQ(r.slipCount(), 0);
  EXPECT_TRUE(r.find(e.sats[1].sat, '2', 'W')->half_cycle);
  r = det.process(s.epoch(12));  // resolved: bit 1 clears, new arc
  EXPECT_EQ(r.find(e.sats[1].sat, '2', 'W')->reasons, kSlipHalfCycle);
  EXPECT_EQ(det.arcId(e.sats[1].sat, '2', 'W'), 2);
  e = s.epoch(13);
  e.flag = 1;  // power failure
  r = det.process(e);
  EXPECT_EQ(r.slipCount(), static_cast<int>(r.signals.size()));
  for (const SignalSlip& x : r.signals) EXPECT_NE(x.reasons & kSlipEpochFlag, 0u);
}

TEST(CycleSlip, ReceiverClockJumpIsNotASlip) {
  Synth s(7, 15);
  CycleSlipDetector det;
  const auto reps = run(s, det, 60, [&](int t) { if (t == 30) s.clock_jump_m += 1e-3 * kSpeedOfLight; });
  EXPECT_EQ(countSlips(reps), 0);
  CycleSlipOptions no_common;
  no_common.dop_remove_common = false;
  Synth s2(7, 15);
  CycleSlipDetector det2(no_common);
  const auto reps2 = run(s2, det2, 60, [&](int t) { if (t == 30) s2.clock_jump_m += 1e-3 * kSpeedOfLight; });
  EXPECT_EQ(reps2[30].slipCount(), 14);
}

TEST(CodeMinusPhase, ValuesAndEpochDifference) {
  Synth s(3, 16);
  s.noise = {0.0, 0.0, 0.0};
  const ObsEpoch e0 = s.epoch(0), e1 = s.epoch(1);
  const std::vector<CmpObs> c0 = codeMinusPhase(e0);
  std::vector<CmpObs> c1 = codeMinusPhase(e1);
  ASSERT_EQ(c0.size(), 6u);
  // CMP = 2 I - lambda N on L1: noise-free here.
  const SynthSat& sat = s.sats()[0];
  EXPECT_NEAR(c0[0].cmp_m, 2 * sat.iono0 - kL1 * sat.n1, 1e-5);
  EXPECT_NEAR(c0[1].cmp_m, 2 * kGamma * sat.iono0 - kL2 * sat.n2, 1e-5);
  differenceCmp(c0, c1);
  EXPECT_NEAR(c1[0].dcmp_m, 2 * sat.iono_rate, 1e-5);
  differenceCmp(c0, c1, {{sat.sat, '1', 'C'}});
  EXPECT_TRUE(std::isnan(c1[0].dcmp_m));
  EXPECT_FALSE(std::isnan(c1[1].dcmp_m));
  EXPECT_TRUE(std::isnan(codeMinusPhase(kNaN, 1.0, kL1)));
  EXPECT_TRUE(std::isnan(signalWavelength(SatId{System::GLO, 5}, '1')));
  EXPECT_NEAR(signalWavelength(SatId{System::GLO, 5}, '1', {{5, -4}}),
              kSpeedOfLight / (1602e6 - 4 * 0.5625e6), 1e-12);
}

std::optional<std::filesystem::path> septentrioRover() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  const auto p = *root / "gnss" / "matrtklib_static_septentrio_2024" / "rover.obs";
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p;
}

TEST(CycleSlipRealData, RinexDopplerSignMatchesPhase) {
  const auto path = septentrioRover();
  if (!path) GTEST_SKIP() << "shared data not found";
  Diagnostics diag;
  const ObsData data = readRinexObs(path->string(), diag);
  ASSERT_GT(data.epochs.size(), 100u);
  // For every GPS L1C pair of consecutive epochs: dPhi against the mean Doppler times dt.
  double sum_plus = 0, sum_minus = 0, sum_code = 0;
  int n = 0;
  for (size_t k = 1; k < data.epochs.size(); ++k) {
    const ObsEpoch& a = data.epochs[k - 1];
    const ObsEpoch& b = data.epochs[k];
    const double dt = b.time - a.time;
    for (const SatObs& sb : b.sats) {
      if (sb.sat.sys != System::GPS) continue;
      const SatObs* sa = a.find(sb.sat);
      const SignalObs* ob = sb.find('1', 'C');
      const SignalObs* oa = sa ? sa->find('1', 'C') : nullptr;
      if (!oa || !ob || !std::isfinite(oa->doppler_hz) || !std::isfinite(ob->doppler_hz) ||
          !std::isfinite(oa->phase_cyc) || !std::isfinite(ob->phase_cyc) || (ob->lli & 1))
        continue;
      const double dphi = ob->phase_cyc - oa->phase_cyc;
      const double dop = 0.5 * (oa->doppler_hz + ob->doppler_hz) * dt;
      sum_plus += std::abs(dphi + dop);
      sum_minus += std::abs(dphi - dop);
      sum_code += std::abs(dphi * kL1 - (ob->code_m - oa->code_m));
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  // dPhi = -D dt: the residual with the plus sign is at the Doppler noise level (~0.2 cycles),
  // the other is twice the range rate (hundreds of cycles). The phase follows the range.
  EXPECT_LT(sum_plus / n, 0.5);
  EXPECT_GT(sum_minus / n, 50.0);
  EXPECT_LT(sum_code / n, 2.0);
}

TEST(CycleSlipRealData, SeptentrioStaticHasNoSlipsButLli) {
  const auto path = septentrioRover();
  if (!path) GTEST_SKIP() << "shared data not found";
  Diagnostics diag;
  const ObsData data = readRinexObs(path->string(), diag);
  CycleSlipDetector det({}, data.header.glonass_slots);
  int other = 0, lli = 0, signals = 0;
  std::string first_other;
  for (const ObsEpoch& e : data.epochs) {
    const SlipReport r = det.process(e);
    for (const SignalSlip& s : r.signals) {
      ++signals;
      if (!s.slipped()) continue;
      if (s.reasons & (kSlipLli | kSlipHalfCycle | kSlipEpochFlag)) {
        ++lli;
      } else {
        if (other++ == 0)
          first_other = s.sat.toString() + " " + s.band + s.attr + " " + e.time.toString() + " " +
                        slipReasonString(s.reasons);
      }
    }
  }
  EXPECT_GT(signals, 40000);
  EXPECT_EQ(other, 0) << "first: " << first_other;
  RecordProperty("lli_slips", lli);
}

}  // namespace
}  // namespace canyon::gnss
