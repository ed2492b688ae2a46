#include "sim/route.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "sim/random.h"
#include "sim/trajectory.h"

namespace canyon::sim {
namespace {

Eigen::Vector2d world(const StreetGrid& g, const Eigen::Vector2i& c) { return g.crossing(c.x(), c.y()); }
Eigen::Vector2d right(const Eigen::Vector2i& d) { return {static_cast<double>(d.y()), static_cast<double>(-d.x())}; }
Eigen::Vector2d dirW(const Eigen::Vector2i& d) { return d.cast<double>(); }
// Millimetre coordinates keep scenario files readable.
Waypoint wp(const Eigen::Vector2d& p, double stop_s) {
  return {std::round(p.x() * 1e3) / 1e3, std::round(p.y() * 1e3) / 1e3, stop_s};
}

// The IMU stands this far before the kerb line of the crossing street; the front bumper is then
// about 2 m before the zebra crossing at the edge of the crossing.
constexpr double kStopBeforeCrossing_m = 4.0;

}  // namespace

std::vector<Waypoint> laneRoute(const StreetGrid& g, const std::vector<Eigen::Vector2i>& cr, const TrajectorySpec& spec) {
  if (cr.size() < 2) throw std::invalid_argument("route: needs at least two crossings");
  // Unit steps in grid indices, one per leg.
  std::vector<Eigen::Vector2i> dirs;
  for (std::size_t k = 0; k + 1 < cr.size(); ++k) {
    const Eigen::Vector2i d = cr[k + 1] - cr[k];
    if ((d.x() != 0) == (d.y() != 0))
      throw std::invalid_argument("route: crossings " + std::to_string(k) + " and " + std::to_string(k + 1) +
                                  " are not on one street");
    dirs.push_back({d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0), d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0)});
  }
  // Every crossing passed, with the directions in and out.
  struct Pass {
    Eigen::Vector2i at, in, out;
  };
  std::vector<Pass> passes;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    Eigen::Vector2i c = cr[k];
    while (c != cr[k + 1]) {
      c += dirs[k];
      const bool last_of_leg = c == cr[k + 1];
      if (last_of_leg && k + 1 == dirs.size()) break;  // the final crossing is not reached
      passes.push_back({c, dirs[k], last_of_leg ? dirs[k + 1] : dirs[k]});
    }
  }
  for (const Pass& p : passes)
    if (p.in == -p.out) throw std::invalid_argument("route: U-turn at a crossing");

  const double off = spec.lane_offset_m;
  std::vector<Waypoint> wps;
  const Eigen::Vector2i d0 = dirs.front(), dn = dirs.back();
  const Eigen::Vector2d start = 0.5 * (world(g, cr[0]) + world(g, cr[0] + d0)) + off * right(d0);
  const Eigen::Vector2d end = 0.5 * (world(g, cr.back() - dn) + world(g, cr.back())) + off * right(dn);
  wps.push_back(wp(start, 0.0));
  int count = 0;
  for (const Pass& p : passes) {
    const bool stop = spec.stop_every > 0 && ++count % spec.stop_every == 0;
    const Eigen::Vector2d x = world(g, p.at);
    if (p.in == p.out) {
      if (!stop) continue;
      // The cross street is perpendicular to the travel direction.
      const double half = p.in.x() != 0 ? g.nsRoadHalf(p.at.x()) : g.ewRoadHalf(p.at.y());
      const Eigen::Vector2d s = x - (half + kStopBeforeCrossing_m) * dirW(p.in) + off * right(p.in);
      wps.push_back(wp(s, spec.stop_duration_s));
    } else {
      const Eigen::Vector2d c = x + off * right(p.in) + off * right(p.out);
      wps.push_back(wp(c, stop ? spec.stop_duration_s : 0.0));
    }
  }
  wps.push_back(wp(end, 0.0));
  return wps;
}

std::vector<Eigen::Vector2i> randomCrossings(const StreetGrid& g, const TrajectorySpec& spec, double duration_s) {
  Rng rng(deriveSeed(spec.route_seed, "route"));
  const int mi = g.countNs() / 2, mj = g.countEw() / 2;
  Eigen::Vector2i dir(1, 0);
  std::vector<Eigen::Vector2i> route = {{std::max(0, mi - 1), mj}};
  route.push_back(route.back() + dir);
  auto inside = [&](const Eigen::Vector2i& c) {
    return c.x() >= 0 && c.y() >= 0 && c.x() < g.countNs() && c.y() < g.countEw();
  };
  // Conservative time estimate, so the route lasts at least duration_s.
  const double pitch = 0.5 * (g.nsWidth(0) + g.ewWidth(0)) + (g.countNs() > 1 ? std::abs(g.nsX(1) - g.nsX(0)) : 100.0);
  const double per_stop = spec.stop_duration_s + 2.0 * 1.875 * spec.cruise_speed_mps / spec.max_accel_mps2;
  double t = spec.start_still_s + 1.875 * spec.cruise_speed_mps / spec.max_accel_mps2;
  int crossings = 0;
  while (t < duration_s + 30.0 && route.size() < 100000) {
    const Eigen::Vector2i here = route.back();
    const Eigen::Vector2i left(-dir.y(), dir.x()), rightd(dir.y(), -dir.x());
    struct Option {
      Eigen::Vector2i d;
      double w;
    };
    std::vector<Option> opts;
    for (const Option& o : {Option{dir, 0.5}, Option{left, 0.25}, Option{rightd, 0.25}})
      if (inside(here + o.d)) opts.push_back(o);
    if (opts.empty()) throw std::invalid_argument("route: the street grid is too small");
    double total = 0.0;
    for (const auto& o : opts) total += o.w;
    double r = rng.uniform() * total;
    Eigen::Vector2i next = opts.back().d;
    for (const auto& o : opts) {
      if (r < o.w) {
        next = o.d;
        break;
      }
      r -= o.w;
    }
    t += pitch / (0.8 * spec.cruise_speed_mps) + (next != dir ? 6.0 : 0.0);
    if (spec.stop_every > 0 && ++crossings % spec.stop_every == 0) t += per_stop;
    dir = next;
    route.push_back(here + dir);
  }
  // One more block: the end point lies halfway into the last block.
  const Eigen::Vector2i last = route.back();
  if (inside(last + dir)) route.push_back(last + dir);
  return route;
}

}  // namespace canyon::sim

namespace canyon::sim {

std::vector<Waypoint> autoRoute(const StreetGrid& grid, const TrajectorySpec& spec, double duration_s) {
  // randomCrossings estimates the driving time; check it on the real trajectory.
  for (double target = duration_s;; target *= 1.25) {
    TrajectorySpec s = spec;
    s.waypoints = laneRoute(grid, randomCrossings(grid, spec, target), spec);
    if (VehicleTrajectory(s).arrivalTime() > duration_s + 5.0 || target > 100.0 * duration_s + 1000.0) return s.waypoints;
  }
}

}  // namespace canyon::sim
