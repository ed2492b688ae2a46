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
/// The epoch's GPS time: the receiver time tag minus the receiver clock offset of the first
/// system with a clock (GPS when present), as RTKLIB writes it. Receivers that steer their time
/// tags only every few minutes (the GEONET ones by up to 2 ms) would otherwise not line up with
/// truth or with other tools' solutions.
GpsTime receptionTime(const gnss::SppSolution& s);
/// ECEF vector from the marker to the antenna reference point: the header's ANTENNA: DELTA
/// H/E/N in the local ENU frame at `near_ecef`. spp and rtk solve for the antenna and write the
/// marker (antenna minus this), as RTKLIB does; rtk-ins uses calib.yaml's lever arm instead.
Eigen::Vector3d antennaDeltaEcef(const gnss::ObsHeader& h, const Eigen::Vector3d& near_ecef);
SolutionEpoch toSolutionEpoch(const gnss::SppSolution& s);

/// Solves every rover epoch and writes each solution; returns the counts.
RunStats runSpp(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out);

}  // namespace canyon::pipeline
