#pragma once
// Acceptance and partial fixing of integer ambiguities on top of lambdaSearch (lambda.h).
//
// Ratio test (Euler & Schaffrin 1991; Verhagen & Teunissen 2013, "The ratio test for future
// GNSS ambiguity resolution", GPS Solut 17:535-548): accept the best candidate z1 if
//     R = F(z2) / F(z1) >= c,   F(z) = (z - a)^T Q^-1 (z - a),
// with a constant c (3 by default) or a fixed-failure-rate c found by Monte Carlo for the
// given Q (fixedFailureRateThreshold): the smallest c for which P(wrong fix and R >= c) <= P_f.
//
// Bootstrapped success rate (Teunissen 1998, "Success probability of integer GPS ambiguity
// rounding and bootstrapping", J Geodesy 72:606-612), a sharp lower bound of the ILS success
// rate when evaluated on the decorrelated conditional variances D_i:
//     P_s = prod_i (2 Phi(1 / (2 sqrt(D_i))) - 1) = prod_i erf(1 / (2 sqrt(2 D_i))).
//
// Partial ambiguity resolution (Teunissen, de Jonge & Tiberius 1999; Verhagen et al. 2011):
// the full set is tried first; while it fails the ratio test or the minimum success rate, the
// most doubtful ambiguity is removed and the rest is tried again, down to min_ambiguities.
// Doubt is either
//   - kScore: an effective variance, the float variance inflated by what Q does not model,
//       s_i = sigma_i^2 * max(1, sin^2(el_ref) / sin^2(el_i)) * max(1, arc_ref / arc_i),
//     i.e. the 1/sin^2(el) law of multipath and residual atmosphere below el_ref, and the
//     1/k convergence of an arc only k epochs old; the largest s_i goes first;
//   - kSuccessRate: greedily the ambiguity whose removal maximises the bootstrapped success
//     rate of the remaining subset (n decorrelations per step).
//
// Wide lane first (dual frequency): N_w = N1 - N2 has a long wavelength and is fixed first;
// the L1 ambiguities are then conditioned on the fixed wide lanes (least-squares conditioning):
//     a_1|w = a_1 - Q_1w Q_ww^-1 (a_w - z_w),  Q_1|w = Q_11 - Q_1w Q_ww^-1 Q_w1,
// and fixed in a second search; N2 = N1 - N_w follows where both are fixed.
//
// Validation of a fixed solution: its phase residuals r_i with sigmas sigma_i must pass the
// global test sum (r_i / sigma_i)^2 <= chi2_{1-alpha}(dof) and the local tests
// |r_i| / sigma_i <= Phi^-1(1 - alpha / (2 n)) (Baarda's w-test with a Bonferroni level).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "gnss/lambda.h"

namespace canyon::gnss {

/// F(z2) / F(z1) of a lambdaSearch result with m >= 2; 0 if fewer than two candidates, +inf if
/// F(z1) = 0 < F(z2).
double ratioStatistic(const LambdaResult& r);

/// Bootstrapped success rate from conditional variances D (cycles^2), in [0, 1].
double bootstrapSuccessRate(const Eigen::VectorXd& D);
/// Same for a covariance, decorrelated first; 0 if Q is not positive definite.
double bootstrapSuccessRate(const Eigen::MatrixXd& Q);

struct FfRatioOptions {
  double failure_rate = 1e-3;  ///< tolerated P(wrong fix accepted)
  int samples = 20000;         ///< Monte Carlo draws (need >> 1 / failure_rate)
  uint32_t seed = 1;           ///< for reproducible thresholds
  double max_threshold = 100;  ///< cap (a model too weak to fix at P_f gives this)
};
struct FfRatio {
  double threshold = 1.0;     ///< ratio threshold c >= 1
  double ils_failure = 0.0;   ///< Monte Carlo ILS failure rate before any test
  bool ok = false;            ///< false if Q is not positive definite
};
/// Fixed-failure-rate ratio threshold by simulation of a ~ N(0, Q) (Teunissen & Verhagen 2009,
/// "The GNSS ambiguity ratio-test revisited", Surv Rev 41:138-151): c is the smallest value
/// with #(z1 != 0 and F2/F1 >= c) <= failure_rate * samples.
FfRatio fixedFailureRateThreshold(const Eigen::MatrixXd& Q, const FfRatioOptions& opt = {});

/// Per-ambiguity metadata for partial fixing.
struct AmbiguityInfo {
  int id = -1;                      ///< the caller's key, passed through
  double elevation_rad = 1.5707963267948966;  ///< of the (non-reference) satellite, rad
  int arc_epochs = 1000000;         ///< epochs since the ambiguity's arc began
  int frequency = 0;                ///< 0 L1/E1/B1, 1 L2, 2 L5, ... (passed through)
  bool wide_lane = false;           ///< a wide-lane (N1 - N2) ambiguity (passed through)
};

enum class DropOrder { kScore, kSuccessRate };

struct ParOptions {
  double ratio_threshold = 3.0;     ///< accept if F2/F1 >= this (ignored if ffrt_failure_rate > 0)
  double ffrt_failure_rate = 0.0;   ///< > 0: per-subset fixed-failure-rate threshold (slow)
  int ffrt_samples = 20000;         ///< Monte Carlo draws for that threshold
  double min_success_rate = 0.99;   ///< bootstrapped success rate required of the subset
  int min_ambiguities = 4;          ///< never fix fewer than this
  DropOrder order = DropOrder::kScore;
  double ref_elevation_rad = 0.5235987755982988;  ///< el_ref of the score (30 deg)
  int ref_arc_epochs = 10;          ///< arc_ref of the score, epochs
  long max_nodes = 1'000'000;       ///< search budget per LAMBDA call
};

struct ParResult {
  bool fixed = false;
  std::vector<int> subset;      ///< indices into the input of the tried/fixed set, ascending
  Eigen::VectorXd fixed_amb;    ///< integers for `subset` (when fixed)
  std::vector<int> dropped;     ///< indices removed, in the order of removal
  double ratio = 0.0;           ///< F2/F1 of the last subset tried (the fixed one if fixed)
  double ratio_threshold = 0.0; ///< threshold that subset was held to
  double success_rate = 0.0;    ///< bootstrapped success rate of that subset
  LambdaStatus status = LambdaStatus::kBadInput;  ///< of the last LAMBDA call
};

/// Doubt score s_i of the kScore order (see above); var in cycles^2.
double ambiguityDoubtScore(double var, const AmbiguityInfo& info, const ParOptions& opt);

/// Partial ambiguity resolution of the float ambiguities a (cycles) with covariance Q, info one
/// entry per ambiguity (empty: defaults). Entries with non-finite a or non-positive variance are
/// dropped first.
ParResult resolvePartial(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                         const std::vector<AmbiguityInfo>& info, const ParOptions& opt = {});

/// Gaussian conditioning of x ~ N(x, Q) on x[fixed_idx] = values: the mean and covariance of
/// the other entries (rest_idx, ascending). Returns false if Q[fixed, fixed] is singular.
bool conditionOnFixed(const Eigen::VectorXd& x, const Eigen::MatrixXd& Q,
                      const std::vector<int>& fixed_idx, const Eigen::VectorXd& values,
                      std::vector<int>& rest_idx, Eigen::VectorXd& x_rest, Eigen::MatrixXd& Q_rest);

struct WideLaneFirstOptions {
  ParOptions wide_lane;    ///< first search, over N1 - N2
  ParOptions narrow_lane;  ///< second search, over N1 | fixed wide lanes
};
struct WideLaneFirstResult {
  ParResult wide_lane;          ///< indices 0..n-1 as for N1
  ParResult l1;                 ///< over the conditioned N1
  Eigen::VectorXd wl_float;     ///< N1 - N2
  Eigen::MatrixXd Q_wl;
  Eigen::VectorXd l1_conditioned;   ///< N1 | fixed wide lanes (all n)
  Eigen::MatrixXd Q_l1_conditioned;
  std::vector<int> both_fixed;  ///< indices with wide lane and L1 fixed
  Eigen::VectorXd n1_fixed, n2_fixed;  ///< for both_fixed; N2 = N1 - N_w
};
/// Dual-frequency fixing, wide lane first. n1, n2: float ambiguities (cycles) of the same n
/// satellites; Q: 2n x 2n covariance of [n1; n2]; info: n entries (empty: defaults).
WideLaneFirstResult resolveWideLaneFirst(const Eigen::VectorXd& n1, const Eigen::VectorXd& n2,
                                         const Eigen::MatrixXd& Q,
                                         const std::vector<AmbiguityInfo>& info,
                                         const WideLaneFirstOptions& opt = {});

struct ResidualValidationOptions {
  double alpha = 1e-3;  ///< false-rejection probability of each test
  int dof = 0;          ///< redundancy n_obs - n_params; <= 0: the number of residuals
};
struct ResidualValidation {
  bool accepted = false;
  double chi2 = 0.0;         ///< sum (r_i / sigma_i)^2
  double chi2_bound = 0.0;   ///< chi2_{1-alpha}(dof)
  double max_normalized = 0.0;
  double local_bound = 0.0;  ///< Phi^-1(1 - alpha / (2 n))
  int worst = -1;            ///< index of the largest |r_i| / sigma_i
};
/// Accepts a fixed solution only if its (uncorrelated, or whitened with sigmas 1) residuals pass
/// the global chi-square and the local w-tests. Empty, mismatched or non-finite input, or a
/// sigma <= 0, is rejected.
ResidualValidation validateFixedResiduals(const Eigen::VectorXd& residuals,
                                          const Eigen::VectorXd& sigmas,
                                          const ResidualValidationOptions& opt = {});

}  // namespace canyon::gnss
