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

SppStage::SppStage(const SolveConfig& cfg, const GnssInputs& in)
    : use_filter_(cfg.spp_doppler_filter), seq_(sppOptionsFor(cfg)), filter_(cfg.spp_filter) {
  if (in.rover.header.approx_pos.norm() > 6.0e6) seq_.setPosition(in.rover.header.approx_pos);
}

gnss::SppSolution SppStage::solve(const gnss::ObsEpoch& epoch, const gnss::NavData& nav) {
  gnss::SppSolution s = seq_.solve(epoch, nav);
  coasted_ = false;
  if (s.valid && use_filter_) {
    const gnss::SppFilterOutput f = filter_.update(s);
    s.pos = f.pos;
    s.pos_cov = f.pos_cov;
    coasted_ = f.coasted;
  }
  return s;
}

RunStats runSpp(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out) {
  RunStats st;
  // The sequence carries the last position and the inter-system clock offsets from epoch to
  // epoch; under blockage one system with two satellites still helps once its offset is known.
  SppStage spp(cfg, in);
  Progress progress("spp", in.rover.epochs.size());
  for (const auto& epoch : in.rover.epochs) {
    ++st.epochs;
    progress.update(st.epochs);
    const gnss::SppSolution s = spp.solve(epoch, in.nav);
    for (const auto& sat : s.sats)
      if (!sat.used) ++st.rejected_obs;
    if (!s.valid) continue;
    if (spp.lastCoasted()) ++st.gated_fixes;
    SolutionEpoch e = toSolutionEpoch(s);
    e.pos -= antennaDeltaEcef(in.rover.header, e.pos);  // antenna -> marker
    out.write(e);
    ++st.solutions;
    ++st.by_quality[static_cast<std::size_t>(e.quality)];
  }
  out.finish();
  return st;
}

}  // namespace canyon::pipeline
