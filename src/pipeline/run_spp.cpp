#include "pipeline/run_spp.h"

#include "common/progress.h"
#include "gnss/spp.h"

namespace canyon::pipeline {

gnss::SppOptions sppOptionsFor(const SolveConfig& cfg) {
  gnss::SppOptions o = cfg.spp;
  o.elevation_mask_deg = cfg.elevation_mask_deg;
  o.systems_mask = cfg.systemsMask();
  return o;
}

SolutionEpoch toSolutionEpoch(const gnss::SppSolution& s) {
  SolutionEpoch e;
  e.time = s.time;
  e.quality = Quality::Single;
  e.pos = s.pos;
  e.pos_cov = s.pos_cov;
  e.vel = s.vel;
  e.has_velocity = s.has_velocity;
  e.num_sats = s.num_used;
  e.gdop = s.gdop;
  e.clock_drift_mps = s.clock_drift_mps;
  return e;
}

RunStats runSpp(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out) {
  const gnss::SppOptions opt = sppOptionsFor(cfg);
  RunStats st;
  std::optional<Eigen::Vector3d> prior;
  if (in.rover.header.approx_pos.norm() > 6.0e6) prior = in.rover.header.approx_pos;
  Progress progress("spp", in.rover.epochs.size());
  for (const auto& epoch : in.rover.epochs) {
    ++st.epochs;
    progress.update(st.epochs);
    const gnss::SppSolution s = gnss::solveSpp(epoch, in.nav, opt, prior);
    for (const auto& sat : s.sats)
      if (!sat.used) ++st.rejected_obs;
    if (!s.valid) continue;
    SolutionEpoch e = toSolutionEpoch(s);
    prior = e.pos;
    out.write(e);
    ++st.solutions;
    ++st.by_quality[static_cast<std::size_t>(e.quality)];
  }
  out.finish();
  return st;
}

}  // namespace canyon::pipeline
