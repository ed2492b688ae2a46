#pragma once
// Core of single-point positioning, independent of ephemerides and RINEX, so that it can be
// tested with synthetic satellites: Gauss-Newton weighted least squares on corrected
// pseudoranges with one receiver clock per system (optionally tied by an inter-system clock
// prior), DOPs, an MSAC consensus start, IGG-III robust re-weighting with an optional
// two-sided (NLOS-aware) error model, and the chi-square consistency test with fault detection
// and exclusion (RAIM FDE). solveSpp() (spp.h) builds RangeMeasurements from observations and
// calls solveWls().
//
// Measurement model (all quantities in metres, ECEF):
//   pr_i = geometricRange(s_i, p) + c dt_r[sys_i] + e_i,   e_i ~ N(0, variance_i)
// where pr_i is the pseudorange with the satellite clock, group delay, ionosphere and
// troposphere removed. Unknowns x = [p (3), c dt_r for each system present]. Linearised row:
//   H_i = [ -u_i^T, 1 in the column of sys_i ],  u_i = (s_i - p) / |s_i - p|.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/geodesy.h"
#include "gnss/satellite_id.h"

namespace canyon::gnss {

/// One pseudorange ready for the position solve (see the model above).
/// Optionally the error model is two-sided: variance_m2 applies to positive residuals
/// (pseudorange longer than the model, as NLOS reception and multipath make it) and
/// variance_neg_m2 to negative ones. The loss v^2 / var(sign v) stays convex and C1, so the
/// Gauss-Newton iteration (weights by the sign at the current iterate) still converges.
struct RangeMeasurement {
  SatId sat;
  Eigen::Vector3d sat_pos = Eigen::Vector3d::Zero();  ///< ECEF at transmission, m
  double pr_m = 0.0;          ///< corrected pseudorange, m
  double variance_m2 = 1.0;   ///< a-priori variance (of positive residuals if two-sided), m^2
  double variance_neg_m2 = 0.0;  ///< variance of negative residuals, m^2; 0: variance_m2
};

/// The variance that applies to a residual (pseudorange minus model) of measurement m.
double varianceFor(const RangeMeasurement& m, double residual);

/// Options of the core solve. The defaults are a plain fit with FDE; SppOptions turns the
/// robust and consensus steps on.
struct WlsOptions {
  int max_iterations = 15;       ///< Gauss-Newton iterations per fit
  double convergence_m = 1e-4;   ///< stop when the state update norm is below, m
  bool raim_fde = true;          ///< chi-square test and leave-one-out exclusion
  double raim_pfa = 1e-3;        ///< false-alarm probability of the test
  int raim_max_exclusions = 3;   ///< at most this many measurements excluded
  bool robust = false;           ///< IGG-III re-weighting of standardised residuals
  double robust_k0 = 2.0;        ///< |standardised residual| below: full weight
  double robust_k1 = 5.0;        ///< above: weight 0 (rejected); between: IGG-III taper
  /// k0 and k1 are multiplied by this for negative residuals (pseudorange shorter than the
  /// model): NLOS reception and multipath mostly lengthen the code, so large positive
  /// residuals are the suspects. 1 gives the symmetric IGG-III.
  double robust_negative_factor = 2.0;
  int robust_max_iterations = 20;  ///< re-weighting passes
  bool consensus = false;        ///< start the robust fit from a consensus (MSAC) subset
  int consensus_trials = 300;    ///< subsets tried (all of them when there are fewer)
  double consensus_threshold = 4.0;  ///< |residual| / sigma of an inlier in the consensus score
  double max_gdop = 30.0;        ///< larger GDOP: invalid
};

struct Dops {
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0, tdop = 0;
};

/// Soft prior on the receiver clock offsets between systems (inter-system biases: receiver
/// hardware delays and system-time offsets, constant over a session). For the systems present
/// in a fit with valid offsets, the first (lowest index) is the reference r and each other s
/// adds the pseudo-observation  clock_s - clock_r = offset_m[s] - offset_m[r],  sigma sigma_m.
struct ClockPrior {
  std::array<double, kNumSystems> offset_m{};
  std::array<bool, kNumSystems> valid{};
  double sigma_m = 1.0;
  bool any() const;  ///< at least two valid offsets
};

/// One Gauss-Newton fit (no robustness, no exclusion). weight[i] multiplies 1/variance_i; a
/// measurement with weight 0 is left out (its residual is still reported).
struct RangeFit {
  bool ok = false;           ///< converged with a full-rank normal matrix
  std::string reason;        ///< why not ok
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  std::array<double, kNumSystems> clock_m{};
  std::array<bool, kNumSystems> clock_valid{};
  std::array<int, kNumSystems> clock_col{};  ///< column of each system's clock in cov, -1 if none
  Eigen::MatrixXd cov;       ///< (3 + clocks)^2, order x y z then clocks by system index
  std::vector<double> residual_m;  ///< pr - model at the final state, every measurement
  double sse = 0.0;          ///< sum over active of weight v^2 / variance
  int num_active = 0, num_params = 0, dof = 0;
  int num_constraints = 0;   ///< clock-prior rows (counted in dof and sse)
  int iterations = 0;
};

RangeFit fitRanges(const std::vector<RangeMeasurement>& meas, const std::vector<double>& weight,
                   const Eigen::Vector3d& start, int max_iterations = 15,
                   double convergence_m = 1e-4, const ClockPrior* prior = nullptr);

/// Result of solveWls: the fit after robust re-weighting and exclusions.
struct WlsResult {
  bool valid = false;
  std::string reason;        ///< why invalid
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();  ///< ECEF, m^2 (a-priori variances)
  std::array<double, kNumSystems> clock_m{};
  std::array<bool, kNumSystems> clock_valid{};
  std::vector<double> residual_m;  ///< post-fit residual of every input measurement
  std::vector<double> weight;      ///< final weight factor (robust) of every measurement, 0..1
  std::vector<bool> used;          ///< contributes to the final solution (weight > 0)
  std::vector<bool> excluded;      ///< excluded by RAIM FDE or rejected by the robust step
  int num_used = 0;
  int num_excluded = 0;
  int dof = 0;
  double chi2 = 0.0;               ///< weighted residual sum of the final solution
  double chi2_threshold = 0.0;     ///< chi-square quantile 1 - pfa for dof (0 when dof == 0)
  bool consistent = false;         ///< dof >= 1 and chi2 <= chi2_threshold
  Dops dops;
  int iterations = 0;
  int num_constraints = 0;         ///< clock-prior rows used
};

/// Full core solve from `start` (Earth centre works): optional consensus start, optional
/// IGG-III re-weighting, optional RAIM FDE (over what the robust step kept, its weights fixed),
/// DOPs and the GDOP check. Needs >= 3 + (number of systems) observations, clock-prior rows
/// included. DOPs: one clock per system, except that systems tied by the clock prior share
/// one (the limit of a tight prior).
WlsResult solveWls(const std::vector<RangeMeasurement>& meas, const WlsOptions& opt,
                   const Eigen::Vector3d& start = Eigen::Vector3d::Zero(),
                   const ClockPrior* prior = nullptr);

/// Consensus start for the robust fit: MSAC (Torr and Zisserman 2000) over subsets of
/// 4 + (number of systems) active measurements. Each subset is fitted (Gauss-Newton from
/// `start`) and scored over ALL active measurements by sum min(u^2, c^2), u = residual / sigma,
/// c = consensus_threshold; a system without a measurement in the subset takes the median of
/// its residuals as its clock. Subsets are enumerated when there are at most consensus_trials,
/// else drawn with a fixed seed (deterministic), stopping early once an all-inlier subset has
/// been drawn with probability 0.999 at the best inlier ratio found (adaptive RANSAC). Returns the 0/1 inlier weights of the best
/// subset (|u| <= c; c * robust_negative_factor for negative u, which also widens the cap of
/// negative residuals in the score) and its position, or an empty vector when none was fitted.
std::vector<double> consensusWeights(const std::vector<RangeMeasurement>& meas,
                                     const std::vector<char>& active, const Eigen::Vector3d& start,
                                     const WlsOptions& opt, Eigen::Vector3d* pos,
                                     const ClockPrior* prior = nullptr);

/// DOPs in the local ENU frame from unit line-of-sight geometry: rows [-e, -n, -u, clock of
/// group g_i] with unit weights and one clock per distinct group (system). GDOP, TDOP use the
/// clock of the group with most satellites. nullopt if the geometry is singular.
std::optional<Dops> computeDops(const std::vector<AzEl>& azel, const std::vector<int>& group);

/// Statistics of one subset fit, for the generic FDE loop.
struct SubsetFitStats {
  bool ok = false;
  double sse = 0.0;
  int dof = 0;
};
using SubsetFitFn = std::function<SubsetFitStats(const std::vector<char>& active)>;

struct FdeOutcome {
  std::vector<char> active;   ///< final active set
  SubsetFitStats stats;       ///< of the final active set
  double threshold = 0.0;     ///< chi-square quantile for stats.dof
  bool consistent = false;    ///< final set passes the test
  int exclusions = 0;
};

/// Chi-square fault detection and exclusion: if the fit of `active` fails the test
/// (sse > chi2_{1-pfa}(dof)), each active measurement is left out in turn, the subset with
/// the highest p-value (lowest chi-square CDF) is kept, and this repeats until a subset passes,
/// max_exclusions are spent or no subset remains testable (dof >= 1).
FdeOutcome faultDetectionExclusion(std::vector<char> active, const SubsetFitFn& fit, double pfa,
                                   int max_exclusions);

/// IGG-III weight factor of a standardised residual: 1 for |u| <= k0, 0 for |u| > k1, else
/// k0/|u| ((k1 - |u|)/(k1 - k0))^2.
double iggWeight(double u, double k0, double k1);

}  // namespace canyon::gnss
