#pragma once
// Observation weighting models of the RTK and fused modes (`--stochastic elevation|cmp`).
//
// elevation (the paper's scheme A/B model):
//   sigma^2 = sigma0^2                 for el >= 30 deg
//   sigma^2 = sigma0^2 / sin^2(el)     for el <  30 deg
//
// cmp — code-minus-phase multipath weighting (the paper's scheme C/D idea). For one satellite and
// signal, CMP = P - lambda Phi = MP_P + 2 I + lambda N + noise (m). Differenced between epochs on
// one continuous arc, the ambiguity cancels: dCMP = dMP_P + 2 dI + noise. The ionosphere is removed
//  - with two frequencies by the geometry-free phase: dI_1 = (lambda_1 dPhi_1 - lambda_2 dPhi_2) / (g - 1),
//    g = (f_1 / f_2)^2, so dCMP_1 - 2 dI_1 is free of it;
//  - with one frequency by removing its slow trend: the mean of dCMP over a sliding window of epochs
//    (the ionosphere changes by millimetres per second, multipath by decimetres over seconds).
// Two weightings of the resulting multipath indicator m = dCMP (ionosphere removed):
//  - `paper`:  sigma^2 = sigma0^2 / sin^2(m), exactly as written in Li et al. (2025), m read as a
//    number in metres used as an angle in radians. Kept for comparison: it is not dimensionally
//    sound, and it *down*-weights clean satellites (m -> 0 gives sigma -> infinity); see docs/rtk.md.
//  - `rms` (default, ours): sigma^2 = sigma_el^2 + max(0, s_m^2 - s_n^2) / 2, where s_m^2 is the
//    running mean square of m over the arc's window, s_n^2 the part of it expected from code noise
//    alone (2 sigma0_code^2, differencing doubles white noise), and the factor 1/2 converts the
//    variance of an epoch difference of a slowly correlated error back to the error itself. It
//    adds to the elevation model only what the satellite's own data say is multipath.
#include <deque>
#include <map>
#include <string>

#include "gnss/cn0_template.h"
#include "gnss/observation.h"

namespace canyon::gnss {

enum class StochasticModel { Elevation, Cmp };
enum class CmpFormula { Paper, Rms };

struct StochasticOptions {
  StochasticModel model = StochasticModel::Elevation;
  CmpFormula cmp_formula = CmpFormula::Rms;
  double sigma0_code_m = 0.3;      ///< zenith code sigma, m
  double sigma0_phase_m = 0.003;   ///< zenith phase sigma, m
  bool cmp_weights_phase = false;  ///< apply the CMP term to the phase too (scaled by phase/code ratio)
  int cmp_window = 10;             ///< epochs in the running window
  double cmp_max_gap_s = 5.0;      ///< larger gaps restart the arc's statistics
  // C/N0 weighting, under both models: variances x 10^((d - tolerance) / slope) for a deficit d
  // (dB) below the learned LOS C/N0 of the signal's system, band and elevation (cn0_template.h)
  // beyond the tolerance; 1 otherwise and while the template is still learning.
  bool cn0_weighting = true;
  double cn0_tolerance_db = 2.0;   ///< LOS scatter (Septentrio open sky: 90 % within +-4 dB of the fit)
  double cn0_slope_db = 10.0;      ///< code: 10, variance ~ 1 / (C/N0), the thermal-noise law
  bool cn0_weights_phase = true;   ///< a C/N0 factor also weights the phase (an NLOS path delays both)
  double cn0_phase_tolerance_db = 2.0;  ///< the phase's own tolerance and slope (docs/rtk.md)
  double cn0_phase_slope_db = 10.0;
  Cn0TemplateOptions cn0_template;
};

/// The elevation-only variance of the paper: sigma0^2 above 30 deg, sigma0^2/sin^2(el) below.
double elevationVariance(double sigma0, double el_rad);

/// Per (satellite, signal) running statistics of code-minus-phase.
class CmpTracker {
 public:
  explicit CmpTracker(StochasticOptions opt = {}) : opt_(opt), cn0_(opt.cn0_template) {}

  /// Feeds one epoch's code and phase of a signal. `iono_free_dcmp`: when the caller has a second
  /// frequency it passes dI (m, on this signal) to remove; otherwise NaN and the trend is removed.
  /// `slip`: a cycle slip or new arc on this signal (restarts its statistics).
  void update(SatId sat, char band, GpsTime t, double code_m, double phase_m, bool slip, double d_iono_m = kNaN);

  /// Multipath indicator m of the last epoch (ionosphere removed), m; NaN if not yet available.
  double indicator(SatId sat, char band) const;
  /// Running mean square of the indicator, m^2; NaN if fewer than 2 samples.
  double meanSquare(SatId sat, char band) const;

  /// Code variance for this satellite/signal under the configured model, m^2.
  double codeVariance(SatId sat, char band, double el_rad, double cn0_dbhz) const;
  double phaseVariance(SatId sat, char band, double el_rad, double cn0_dbhz) const;
  /// Feeds one signal's rover C/N0 to the learned LOS template of the C/N0 weighting.
  void observeCn0(SatId sat, char band, double el_rad, double cn0_dbhz) { cn0_.observe(sat.sys, band, el_rad, cn0_dbhz); }

 private:
  struct Arc {
    GpsTime last_t;
    double last_cmp = kNaN;
    double last_phase = kNaN;
    double indicator = kNaN;
    std::deque<double> window;  // raw dCMP (trend removal) or iono-free dCMP
  };
  double cn0Factor(SatId sat, char band, double el, double cn0, double tolerance_db, double slope_db) const;
  double cmpExtraVariance(const Arc& a) const;
  StochasticOptions opt_;
  std::map<std::pair<SatId, char>, Arc> arcs_;
  Cn0Template cn0_;
};

StochasticModel parseStochasticModel(const std::string& s);  ///< throws UsageError

}  // namespace canyon::gnss
