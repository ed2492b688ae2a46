#include "pipeline/run_spp.h"

#include "common/geodesy.h"
#include "common/progress.h"
#include "gnss/spp.h"
#include "gnss/spp_filter.h"

namespace canyon::pipeline {

gnss::SppOptions sppOptionsFor(const SolveConfig& cfg) {
  gnss::SppOptions o = cfg.spp;
  o.elevation_mask_deg = cfg.elevation_mask_deg;
  o.systems_mask = cfg.systemsMask();
  return o;
}

GpsTime receptionTime(const gnss::SppSolution& s) {
  for (int k = 0; k < gnss::kNumSystems; ++k)
    if (s.clock_valid[k]) return s.time - s.clock_m[static_cast<std::size_t>(k)] / kSpeedOfLight;
  return s.time;
}

Eigen::Vector3d antennaDeltaEcef(const gnss::ObsHeader& h, const Eigen::Vector3d& near_ecef) {
  if (h.antenna_delta_hen.isZero()) return Eigen::Vector3d::Zero();
  const Geodetic g = ecefToGeodetic(near_ecef);
  const Eigen::Vector3d enu(h.antenna_delta_hen[1], h.antenna_delta_hen[2], h.antenna_delta_hen[0]);
  return rotEcefToEnu(g.lat, g.lon).transpose() * enu;
}

SolutionEpoch toSolutionEpoch(const gnss::SppSolution& s) {
  SolutionEpoch e;
  e.time = receptionTime(s);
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
  // The sequence carries the last position and the inter-system clock offsets from epoch to
  // epoch; under blockage one system with two satellites still helps once its offset is known.
  gnss::SppSequence seq(opt);
  if (in.rover.header.approx_pos.norm() > 6.0e6) seq.setPosition(in.rover.header.approx_pos);
  gnss::SppPositionFilter filter(cfg.spp_filter);
  Progress progress("spp", in.rover.epochs.size());
  for (const auto& epoch : in.rover.epochs) {
    ++st.epochs;
    progress.update(st.epochs);
    const gnss::SppSolution s = seq.solve(epoch, in.nav);
    for (const auto& sat : s.sats)
      if (!sat.used) ++st.rejected_obs;
    if (!s.valid) continue;
    SolutionEpoch e = toSolutionEpoch(s);
    if (cfg.spp_doppler_filter) {
      const gnss::SppFilterOutput f = filter.update(s);
      e.pos = f.pos;
      e.pos_cov = f.pos_cov;
      if (f.coasted) ++st.gated_fixes;
    }
    e.pos -= antennaDeltaEcef(in.rover.header, e.pos);  // antenna -> marker
    out.write(e);
    ++st.solutions;
    ++st.by_quality[static_cast<std::size_t>(e.quality)];
  }
  out.finish();
  return st;
}

}  // namespace canyon::pipeline
