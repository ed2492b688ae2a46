#pragma once
// Epoch-by-epoch single-point positioning over the rover observations. Causal: each epoch uses
// only the previous solution as its a-priori position.
#include "gnss/spp_filter.h"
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
/// SPP of each rover epoch as every mode uses it: the per-epoch fix (SppSequence), its position
/// and covariance replaced by the Doppler-aided filter's when spp.doppler_filter is on. The rtk
/// window takes it as its a-priori position and its restart reference, and writes it where it has
/// no solution of its own; a per-epoch fix in a street canyon can be hundreds of metres off with
/// four or five satellites, and restarting a good window from it is worse than no restart.
class SppStage {
 public:
  SppStage(const SolveConfig& cfg, const GnssInputs& in);
  /// The fix of one epoch (valid == false when there is none); the satellite weights and
  /// exclusions are always the per-epoch fit's.
  gnss::SppSolution solve(const gnss::ObsEpoch& epoch, const gnss::NavData& nav);
  bool lastCoasted() const { return coasted_; }  ///< the filter rejected the last fix

 private:
  bool use_filter_;
  gnss::SppSequence seq_;
  gnss::SppPositionFilter filter_;
  bool coasted_ = false;
};

RunStats runSpp(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out);

}  // namespace canyon::pipeline
