#pragma once
// Error statistics of matched epochs (see matching.h), for all epochs and for fixed (Q=1) ones.
//
// Definitions (errors e, n, u in metres, ENU at truth; h = sqrt(e^2 + n^2); 3D = |(e, n, u)|):
//  - RMS of a component: sqrt(mean(x^2)); horizontal RMS: sqrt(mean(h^2)); 3D RMS likewise.
//  - mean E/N/U: the bias.
//  - percentiles p of 3D and horizontal error: linear interpolation between order statistics,
//    value at rank (n - 1) p / 100 (numpy's default), so the 50 % of {1, 2, 3, 4} is 2.5.
//  - availability: matched epochs of the group / MatchResult::expected_epochs (capped at 1).
//  - fix rate: fixed epochs / matched epochs.
//  - wrong-fix rate: fixed epochs with 3D error > wrong_fix_threshold_m (0.10 m) / fixed epochs.
//  - consistency of the solution's own covariance C (ENU), over the epochs whose C is positive
//    definite: NEES = e^T C^-1 e with e the ENU error. For an honest C it follows chi^2 with 3
//    degrees of freedom: inside the 3-sigma ellipsoid (NEES <= 14.16) at 99.73 % of the epochs,
//    median 2.37. Fewer inside and a larger median mean an over-confident C.
// Quantities of an empty group are NaN.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "eval/matching.h"

namespace canyon {

struct ErrorStats {
  std::size_t epochs = 0;
  double rms_e = 0, rms_n = 0, rms_u = 0, rms_h = 0, rms_3d = 0;
  double mean_e = 0, mean_n = 0, mean_u = 0;
  double p50_h = 0, p68_h = 0, p95_h = 0;
  double p50_3d = 0, p68_3d = 0, p95_3d = 0;
  double max_3d = 0;
};

/// Statistics of ENU errors (m). All NaN but `epochs` for an empty set.
ErrorStats errorStats(const std::vector<Eigen::Vector3d>& enu);

/// Percentile p in [0, 100] by linear interpolation (see above); NaN for an empty set.
double percentile(std::vector<double> values, double p);

struct GroupMetrics {
  std::size_t epochs = 0;
  double availability = 0;    ///< fraction, 0..1
  double fix_rate = 0;        ///< fraction of this group's epochs that are fixed
  double wrong_fix_rate = 0;  ///< fraction of fixed epochs (same for both groups)
  ErrorStats error;
  std::size_t covariance_epochs = 0;  ///< epochs with a positive definite covariance
  double inside_3sigma = 0;   ///< fraction of those with NEES <= kNees3Sigma
  double median_nees = 0;
};

constexpr double kNees3Sigma = 14.1564;  ///< chi^2, 3 degrees of freedom, at 99.73 %
constexpr double kNeesMedian = 2.366;    ///< its median

struct EvalMetrics {
  MatchResult match;  ///< counts, without the per-epoch errors
  double wrong_fix_threshold_m = 0.10;
  std::size_t fixed_epochs = 0, wrong_fixes = 0;
  GroupMetrics all, fixed;
};

/// All figures of an evaluation from matched epochs.
EvalMetrics computeMetrics(const MatchResult& m, double wrong_fix_threshold_m = 0.10);

}  // namespace canyon
