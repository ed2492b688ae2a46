#pragma once
#include <map>
// Causal RTK over the rover epochs: each epoch is paired with the base, solved in the sliding
// window, and written; epochs without a usable base pair fall back to the SPP solution (Q = 5),
// so that every epoch with a position is written and flagged.
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_stats.h"
#include "pipeline/solve_config.h"
#include "solution/writers.h"

namespace canyon::pipeline {

/// Base antenna position: the marker (--base-pos X,Y,Z if given, else the base header's APPROX
/// POSITION XYZ) plus the header's ANTENNA: DELTA H/E/N. Throws InputError/UsageError when
/// neither position is usable.
Eigen::Vector3d basePosition(const SolveConfig& cfg, const GnssInputs& in);

/// The RTK estimator options of the configuration (masks, systems, stochastic model applied).
estimator::RtkOptions rtkOptionsFor(const SolveConfig& cfg);

/// The RTK satellite screen from the robust SPP of the same epoch (RtkEstimator::
/// setSatelliteScreen): +inf for excluded satellites, 1 / weight for down-weighted ones.
/// Empty when cfg.rtk_spp_screen is off or the SPP failed.
std::map<gnss::SatId, double> sppScreen(const SolveConfig& cfg, const gnss::SppSolution& spp);

/// The solution record of an estimator epoch (time, quality, position, velocity, attitude when
/// the window has one, satellites, age, ratio, fixed ambiguities).
SolutionEpoch toSolution(const estimator::RtkEpochResult& r);

RunStats runRtk(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out);

}  // namespace canyon::pipeline
