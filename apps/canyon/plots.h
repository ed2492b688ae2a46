#pragma once
// `canyon eval --plots DIR`: per-epoch data to DIR/eval_epochs.csv, then PNG plots drawn by an
// embedded matplotlib script (python3 + python3-matplotlib, Debian packages):
//   error_3d_enu.png (3D and E/N/U error over time), error_cdf.png, trajectory.png (solution over
//   truth, local ENU), sats_gdop.png (satellites used and GDOP over time).
#include <string>
#include <vector>

#include "eval/matching.h"
#include "solution/solution.h"

namespace canyon::app {

/// Throws std::runtime_error if the folder cannot be written or the plotting script fails.
void writePlots(const std::string& dir, const std::vector<SolutionEpoch>& solution,
                const std::vector<SolutionEpoch>& truth, const MatchResult& match);

}  // namespace canyon::app
