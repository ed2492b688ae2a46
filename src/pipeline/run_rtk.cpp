#include "pipeline/run_rtk.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <sstream>

#include "common/progress.h"
#include "estimator/rtk_estimator.h"
#include "gnss/spp.h"
#include "pipeline/run_spp.h"

namespace canyon::pipeline {

Eigen::Vector3d baseMarker(const SolveConfig& cfg, const GnssInputs& in) {
  if (!cfg.input.base_pos.empty()) {
    std::stringstream ss(cfg.input.base_pos);
    Eigen::Vector3d p;
    char c1 = 0, c2 = 0;
    if (!(ss >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',' || p.norm() < 6.0e6 || p.norm() > 6.5e6)
      throw UsageError(fmt::format("--base-pos '{}': expected ECEF X,Y,Z in metres on the Earth's surface",
                                   cfg.input.base_pos));
    return p;
  }
  const Eigen::Vector3d p = in.base->header.approx_pos;
  if (p.norm() < 6.0e6 || p.norm() > 6.5e6)
    throw InputError(cfg.input.base, 0, "no usable APPROX POSITION XYZ in the base header: give --base-pos X,Y,Z");
  return p;
}

Eigen::Vector3d basePosition(const SolveConfig& cfg, const GnssInputs& in) {
  const Eigen::Vector3d marker = baseMarker(cfg, in);
  return marker + antennaDeltaEcef(in.base->header, marker);
}

estimator::RtkOptions rtkOptionsFor(const SolveConfig& cfg) {
  estimator::RtkOptions ro = cfg.rtk;
  ro.sd.elevation_mask_deg = cfg.elevation_mask_deg;
  ro.sd.systems_mask = cfg.systemsMask();
  ro.sd.cn0_mask_dbhz = cfg.spp.cn0_mask_dbhz;  // one C/N0 mask for every mode
  ro.stochastic.model = gnss::parseStochasticModel(cfg.stochastic);
  ro.stochastic.cmp_formula = cfg.cmp_formula == "paper" ? gnss::CmpFormula::Paper : gnss::CmpFormula::Rms;
  return ro;
}

std::map<gnss::SatId, double> sppScreen(const SolveConfig& cfg, const gnss::SppSolution& spp) {
  std::map<gnss::SatId, double> out;
  if (!cfg.rtk_spp_screen || !spp.valid) return out;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const auto& s : spp.sats) {
    if (s.excluded_by_raim) out[s.sat] = kInf;
    else if (s.used) out[s.sat] = 1.0 / std::max(s.weight, 1e-3);
  }
  return out;
}

SolutionEpoch toSolution(const estimator::RtkEpochResult& r) {
  SolutionEpoch e;
  e.time = r.time;
  e.quality = static_cast<Quality>(r.quality);
  e.pos = r.pos;
  e.pos_cov = r.pos_cov;
  e.vel = r.vel;
  e.has_velocity = true;
  e.num_sats = r.num_sats;
  e.age_s = r.age_s;
  e.ratio = r.ratio;
  e.num_fixed = r.num_fixed;
  if (r.has_attitude) {
    e.has_attitude = true;
    e.q_enu_body = r.q_w_b;
  }
  return e;
}

RunStats runRtk(const SolveConfig& cfg, const GnssInputs& in, SolutionWriter& out) {
  const Eigen::Vector3d base_pos = basePosition(cfg, in);
  const estimator::RtkOptions ro = rtkOptionsFor(cfg);
  estimator::RtkEstimator rtk(ro, in.nav, base_pos);
  rtk.setGlonassChannels(in.rover.header.glonass_slots, in.base->header.glonass_slots);
  gnss::BaseAligner aligner(in.base->epochs, cfg.pair_tolerance_s, ro.max_age_s);

  RunStats st;
  SppStage spp_stage(cfg, in);
  Progress progress("rtk", in.rover.epochs.size());
  for (const auto& epoch : in.rover.epochs) {
    ++st.epochs;
    progress.update(st.epochs);
    const gnss::SppSolution spp = spp_stage.solve(epoch, in.nav);
    double age = 0.0;
    const gnss::ObsEpoch* base = aligner.pair(epoch.time, age);
    SolutionEpoch e;
    if (base && spp.valid) {
      rtk.setSatelliteScreen(sppScreen(cfg, spp));
      const auto r = rtk.process(epoch, *base, age, spp.pos,
                                 spp.has_velocity ? std::optional<Eigen::Vector3d>(spp.vel) : std::nullopt);
      st.rejected_obs += static_cast<std::size_t>(r.rejected);
      st.noteRejections(epoch.time, r.rejections);
      st.noteEvent(epoch.time, r.restarted, r.note);
      if (r.valid) {
        e = toSolution(r);
        e.time = receptionTime(spp);
        e.pos -= antennaDeltaEcef(in.rover.header, r.pos);  // antenna -> marker
        e.gdop = spp.gdop;
      }
    }
    if (e.quality == Quality::None) {
      if (!spp.valid) continue;
      e = toSolutionEpoch(spp);
      e.pos -= antennaDeltaEcef(in.rover.header, e.pos);
    }
    out.write(e);
    ++st.solutions;
    ++st.by_quality[static_cast<std::size_t>(e.quality)];
  }
  out.finish();
  return st;
}

}  // namespace canyon::pipeline
