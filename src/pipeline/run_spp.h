#pragma once
// Epoch-by-epoch single-point positioning over the rover observations. Causal: each epoch uses
// only the previous solution as its a-priori position.
#include "pipeline/solve_config.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_stats.h"
#include "solution/solution.h"
#include "solution/writers.h"

namespace canyon::pipeline {

gnss::SppOptions sppOptionsFor(const SolveConfig& cfg);
SolutionEpoch toSolutionEpoch(const gnss::SppSolution& s);

/// Solves every rover epoch and writes each solution; returns the counts.
RunStats runSpp(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out);

}  // namespace canyon::pipeline
