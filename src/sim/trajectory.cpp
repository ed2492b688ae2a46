#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canyon::sim {

VehicleTrajectory::VehicleTrajectory(const TrajectorySpec& spec) : height_(spec.body_height_m) {
  const auto& wps = spec.waypoints;
  if (wps.size() < 2) throw std::invalid_argument("trajectory: needs at least two waypoints");
  std::vector<Eigen::Vector2d> corners;
  for (const Waypoint& w : wps) corners.emplace_back(w.e_m, w.n_m);
  path_ = PlanarPath(corners, spec.turn_radius_m, spec.turn_transition_m);

  std::vector<SpeedZone> zones;
  zones.push_back({0.0, 0.0, 0.0, spec.start_still_s + wps.front().stop_s});
  for (const PathTurn& t : path_.turns()) {
    const double v = std::min(spec.cruise_speed_mps, std::sqrt(spec.max_lateral_accel_mps2 / t.kappa_max));
    zones.push_back({t.s0, t.s1, v, 0.0});
  }
  for (std::size_t i = 1; i + 1 < wps.size(); ++i) {
    if (wps[i].stop_s <= 0.0) continue;
    double s = path_.cornerS(i);
    const bool turning = std::any_of(path_.turns().begin(), path_.turns().end(),
                                     [&](const PathTurn& t) { return t.corner == static_cast<int>(i); });
    if (turning) s = std::max(s - kStopBeforeTurn_m, 0.5 * (s + path_.cornerS(i - 1)));
    zones.push_back({s, s, 0.0, wps[i].stop_s});
  }
  std::sort(zones.begin(), zones.end(), [](const SpeedZone& a, const SpeedZone& b) {
    return a.s0 != b.s0 ? a.s0 < b.s0 : a.s1 < b.s1;
  });
  // A stop exactly at a turn entry (or two stops at one place) would overlap: merge stops.
  std::vector<SpeedZone> merged;
  for (const SpeedZone& z : zones) {
    if (!merged.empty() && z.s1 == z.s0 && merged.back().s1 == merged.back().s0 && z.s0 == merged.back().s0) {
      merged.back().dwell_s += z.dwell_s;
      continue;
    }
    merged.push_back(z);
  }
  profile_ = SpeedProfile(merged, path_.length(), spec.cruise_speed_mps, spec.max_accel_mps2);
}

BodyState VehicleTrajectory::at(double t) const {
  const AlongTrack m = profile_.at(t);
  const PathPoint pt = path_.at(m.s);
  const double c = std::cos(pt.heading), sn = std::sin(pt.heading);
  const Eigen::Vector3d tan(c, sn, 0.0), nrm(-sn, c, 0.0);
  BodyState b;
  b.t = t;
  b.s = m.s;
  b.p_w_b = {pt.p.x(), pt.p.y(), height_};
  b.v_w_b = m.v * tan;
  b.a_w_b = m.a * tan + m.v * m.v * pt.kappa * nrm;
  b.R_w_b << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;
  b.w_wb_b = {0.0, 0.0, pt.kappa * m.v};
  b.dw_wb_b = {0.0, 0.0, pt.dkappa * m.v * m.v + pt.kappa * m.a};
  return b;
}

}  // namespace canyon::sim
