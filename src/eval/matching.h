#pragma once
// Pairing solution epochs with truth, and the position error of each pair.
//
// Matching (matchToTruth): a solution epoch takes the nearest truth epoch within
// MatchOptions::exact_tol_s (1.5 ms) as it is; otherwise truth is interpolated linearly in ECEF
// between the truth epochs either side, if they are no more than max_gap_s (1.5 s) apart.
// Anything else is unmatched (outside the truth, or in a truth gap). Solution epochs with
// Quality::None carry no position and are counted apart (no_solution).
// Error: solution minus truth, in the ENU frame at the truth point, metres.
//
// Availability denominator (expected_epochs): the epochs a solution at its nominal rate (the
// median spacing of its epochs) would have over its own time span [first, last epoch], counted
// only where truth is available (where a solution epoch could be matched). With solution and
// truth at the same rate this is the number of truth epochs in the solution's span; with a
// fixed truth point it is the whole span at the nominal rate. Epochs missing from the solution
// file (outages) therefore lower availability; time before the first or after the last solution
// epoch does not.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "solution/solution.h"

namespace canyon {

struct MatchOptions {
  double exact_tol_s = 1.5e-3;  ///< nearest truth epoch used as is within this, s (1 ms time-tag steering of receivers still matches)
  double max_gap_s = 1.5;     ///< largest truth spacing to interpolate across, s
};

struct EpochError {
  GpsTime time;
  Quality quality = Quality::None;
  Eigen::Vector3d enu = Eigen::Vector3d::Zero();  ///< solution - truth, ENU at truth, m
  bool interpolated = false;                      ///< truth interpolated (not within exact_tol_s)
  Eigen::Matrix3d cov_enu = Eigen::Matrix3d::Zero();  ///< the solution's own covariance, ENU, m^2
};

struct MatchResult {
  std::vector<EpochError> errors;    ///< matched epochs, in solution order
  std::size_t solution_epochs = 0;   ///< all epochs of the solution
  std::size_t no_solution = 0;       ///< Quality::None epochs (not matched)
  std::size_t unmatched = 0;         ///< epochs with a position but no truth at their time
  std::size_t truth_epochs_in_span = 0;  ///< truth epochs within the solution's time span
  std::size_t expected_epochs = 0;   ///< availability denominator, see the file comment
  double nominal_interval_s = 0.0;   ///< median solution epoch spacing (0 with < 2 epochs)
};

/// Truth position at `t` from time-sorted truth, by the matching rules above; nullopt if none.
/// `interpolated` (optional) tells whether it was interpolated.
std::optional<Eigen::Vector3d> truthAt(const std::vector<SolutionEpoch>& sorted_truth, GpsTime t,
                                       const MatchOptions& opt = {}, bool* interpolated = nullptr);

/// Matches a solution to a truth trajectory (any order; sorted by time here).
MatchResult matchToTruth(const std::vector<SolutionEpoch>& solution, std::vector<SolutionEpoch> truth,
                         const MatchOptions& opt = {});
/// Matches a solution to a fixed truth point (ECEF, m): every epoch with a position matches.
MatchResult matchToPoint(const std::vector<SolutionEpoch>& solution, const Eigen::Vector3d& truth_ecef);

/// Parses "--truth-point LAT,LON,H" (degrees, degrees, metres ellipsoidal) to ECEF. Throws
/// UsageError naming the text if it is not three numbers in range.
Eigen::Vector3d parseTruthPoint(const std::string& lat_lon_h);

/// Moves each truth epoch from the body origin to a point at lever_b in the body frame (e.g. the
/// GNSS antenna, so that spp/rtk solutions, which are antenna positions, can be scored against
/// a body truth): p' = p + R_ecef_enu(p) R_enu_body l_b. Throws std::invalid_argument if an
/// epoch has no attitude.
void moveTruthToLeverArm(std::vector<SolutionEpoch>& truth, const Eigen::Vector3d& lever_b);

}  // namespace canyon
