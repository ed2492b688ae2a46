#pragma once
// Cycle-slip detection per (satellite, signal) on consecutive epochs of one receiver.
//
// Sign convention (RINEX 3.04 sec. 3.3 "Phase" and 3.4 "Doppler", and checked on the Septentrio
// static file in test_cycle_slip): the carrier phase changes in the same sense as the range, and
// the Doppler is positive for approaching satellites (D = -d rho / dt / lambda), so
//     Phi(t2) - Phi(t1) = -(D(t1) + D(t2)) / 2 * (t2 - t1) + (jerk and noise terms).
//
// Each detector sets a reason bit; any bit starts a new arc (a new ambiguity) of the signal:
//  - kSlipLli: LLI bit 0, loss of lock since the previous epoch.
//  - kSlipHalfCycle: LLI bit 1 ("half-cycle ambiguity/slip possible") changed state, i.e. the
//    receiver resolved (or lost) the half-cycle; while bit 1 is set, SignalSlip::half_cycle
//    tells the caller not to fix the ambiguity.
//  - kSlipGap: no phase for more than max_gap_s, or time not increasing.
//  - kSlipEpochFlag: epoch flag 1 (power failure since the previous epoch).
//  - kSlipGeometryFree (two bands a, b of one satellite): GF = lambda_a Phi_a - lambda_b Phi_b
//    (m) varies only with the ionosphere; a slip if
//        |GF(t) - GF(t_prev)| > gf_threshold_m * k_cn0 + gf_rate_m_s * dt,
//    k_cn0 = sqrt(10^((cn0_ref - cn0) / 10)) for the weaker signal below cn0_ref (the PLL
//    thermal noise grows as 1 / sqrt(C/N0)), else 1.
//    Blind to slips with lambda_a dN_a = lambda_b dN_b (e.g. (9, 7) on L1/L2: 4.7 mm).
//  - kSlipMelbourneWubbena (Melbourne 1985; Wubbena 1985): in wide-lane cycles,
//        MW = (Phi_a - Phi_b) - (f_a P_a + f_b P_b) / ((f_a + f_b) lambda_w),  lambda_w = c/(f_a - f_b),
//    free of geometry, clocks and ionosphere, constant on an arc but for code noise. With its
//    running mean m and variance s^2 over the arc (Welford), after mw_min_epochs samples:
//        |MW - m| > mw_k_sigma * s * sqrt(1 + 1/n) + mw_floor_cyc.
//    Blind to dN_a = dN_b, which GF sees ((1, 1) on L1/L2: 5.4 cm).
//  - kSlipDoppler (one frequency suffices): r = dPhi + mean(D) dt (cycles). A receiver clock jump
//    moves phase and code of every satellite alike, not the Doppler, so the across-signal
//    median of lambda r is removed first (with >= 3 signals). A slip if
//        |r| > dop_threshold_cyc * k_cn0 + dop_rate_cyc_s * dt + dop_jerk_m_s3 * dt^3 / (12 lambda),
//    the last term being the trapezoid-rule error for a line-of-sight jerk.
// Pairs: the satellite's first signal with phase (RINEX type order) with each other signal with
// phase on another band. A pair's jump goes to the signal a single-signal test (LLI, half cycle,
// Doppler) already flagged; else, with two or more pairs, to the first signal if all its pairs
// jumped and to the other one if not; with only one pair, to both (with two frequencies one
// cannot tell which slipped).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/time.h"
#include "gnss/cmp.h"
#include "gnss/observation.h"

namespace canyon::gnss {

enum SlipReason : uint32_t {
  kSlipNone = 0,
  kSlipNewSignal = 1u << 0,  ///< first epoch of the signal: arc 0 begins (not a slip)
  kSlipLli = 1u << 1,
  kSlipHalfCycle = 1u << 2,
  kSlipGap = 1u << 3,
  kSlipEpochFlag = 1u << 4,
  kSlipGeometryFree = 1u << 5,
  kSlipMelbourneWubbena = 1u << 6,
  kSlipDoppler = 1u << 7,
};
/// "lli+gf" style list of the reason bits, "none" if none.
std::string slipReasonString(uint32_t reasons);

struct CycleSlipOptions {
  double max_gap_s = 30.0;         ///< a longer gap in a signal's phase starts a new arc, s
  bool use_lli = true;             ///< LLI bit 0
  bool use_half_cycle = true;      ///< changes of LLI bit 1
  bool use_gf = true;
  double gf_threshold_m = 0.03;    ///< GF jump threshold at dt -> 0, m
  double gf_rate_m_s = 0.002;      ///< allowance for ionospheric change, m/s (~0.02 TECU/s)
  bool use_mw = true;
  double mw_k_sigma = 4.0;         ///< MW threshold in running sigmas
  double mw_floor_cyc = 0.6;       ///< added to the MW threshold, wide-lane cycles
  int mw_min_epochs = 3;           ///< MW samples on the arc before it is tested
  bool use_doppler = true;
  double dop_threshold_cyc = 1.0;  ///< Doppler test threshold at dt -> 0, cycles
  double dop_rate_cyc_s = 0.5;     ///< growth with dt for Doppler noise and bias, cycles/s
  double dop_jerk_m_s3 = 1.0;      ///< line-of-sight jerk allowed, m/s^3
  bool dop_remove_common = true;   ///< remove the across-signal median (receiver clock jumps)
  double cn0_ref_dbhz = 35.0;      ///< GF and Doppler thresholds grow below this C/N0 (0: off)
};

/// Outcome for one signal with phase at one epoch.
struct SignalSlip {
  SatId sat;
  char band = '1';
  char attr = 'C';
  int arc = 0;               ///< arc id of the signal after this epoch (+1 at every slip)
  uint32_t reasons = kSlipNone;
  bool half_cycle = false;   ///< LLI bit 1 set now: half-cycle ambiguity unresolved
  double gf_jump_m = kNaN;   ///< largest |GF jump| over this signal's pairs, m (diagnostic)
  double mw_jump_cyc = kNaN; ///< largest |MW - mean|, wide-lane cycles (diagnostic)
  double doppler_residual_cyc = kNaN;  ///< r after common-mode removal, cycles (diagnostic)

  bool slipped() const { return (reasons & ~static_cast<uint32_t>(kSlipNewSignal)) != 0; }
  bool newArc() const { return reasons != kSlipNone; }
  SignalKey key() const { return {sat, band, attr}; }
};

struct SlipReport {
  GpsTime time;
  std::vector<SignalSlip> signals;  ///< every signal with phase in the epoch
  int slipCount() const;            ///< signals with slipped()
  std::vector<SignalKey> newArcs() const;  ///< signals with newArc(), for differenceCmp
  const SignalSlip* find(SatId sat, char band, char attr) const;
};

/// Stateful detector over the epochs of one receiver, in time order.
class CycleSlipDetector {
 public:
  explicit CycleSlipDetector(CycleSlipOptions opt = {}, std::map<int, int> glonass_channels = {});

  SlipReport process(const ObsEpoch& epoch);
  /// Arc id of a signal (-1 if never seen).
  int arcId(SatId sat, char band, char attr) const;
  void reset();

 private:
  struct SignalState {
    int arc = 0;
    GpsTime last_time;
    double phase = kNaN;
    double doppler = kNaN;
    bool half_cycle = false;
  };
  struct PairState {
    int arc_a = -1, arc_b = -1;  // arcs of the two signals the statistics belong to
    GpsTime last_time;
    double gf = kNaN;
    int mw_n = 0;
    double mw_mean = 0.0, mw_m2 = 0.0;  // Welford running mean and sum of squares
  };
  using PairKey = std::pair<SignalKey, SignalKey>;
  struct Pending {  // a pair seen this epoch, committed after all tests
    PairKey key;
    size_t a = 0, b = 0;  // indices into the report
    double gf = kNaN, mw = kNaN;
  };

  void singleSignalTests(const ObsEpoch& epoch, SlipReport& report);
  void dopplerTest(const ObsEpoch& epoch, SlipReport& report);
  void pairTests(const ObsEpoch& epoch, SlipReport& report);
  void commit(const ObsEpoch& epoch, SlipReport& report);

  CycleSlipOptions opt_;
  std::map<int, int> glonass_channels_;
  std::map<SignalKey, SignalState> signals_;
  std::map<PairKey, PairState> pairs_;
  std::vector<const SignalObs*> obs_;  // this epoch's observation of each report entry
  std::vector<Pending> pending_;
};

/// The Doppler-phase residual dPhi + (D1 + D2) / 2 dt in cycles (NaN if unavailable): zero for
/// a continuous phase under the RINEX sign convention above.
double dopplerPhaseResidual(double phase1_cyc, double phase2_cyc, double doppler1_hz,
                            double doppler2_hz, double dt_s);

/// Geometry-free combination lambda_a Phi_a - lambda_b Phi_b, m.
double geometryFree(double phase_a_cyc, double lambda_a_m, double phase_b_cyc, double lambda_b_m);
/// Melbourne-Wubbena combination in wide-lane cycles (frequencies in Hz, codes in m).
double melbourneWubbena(double phase_a_cyc, double phase_b_cyc, double code_a_m, double code_b_m,
                        double f_a_hz, double f_b_hz);

}  // namespace canyon::gnss
