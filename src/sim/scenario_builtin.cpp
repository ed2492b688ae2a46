// The built-in scenarios. `urban-canyon` is the struct defaults; the others change a few keys.
#include "common/diagnostics.h"
#include "sim/route.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"

namespace canyon::sim {
namespace {

Scenario openSky() {
  Scenario s;
  s.name = "open-sky";
  // A low suburb: wide streets, small houses set back from the road.
  s.city.street_width_min_m = 28.0;
  s.city.street_width_max_m = 36.0;
  s.city.height_min_m = 3.0;
  s.city.height_max_m = 9.0;
  s.city.setback_m = 8.0;
  s.city.lot_min_m = 10.0;
  s.city.lot_max_m = 22.0;
  s.city.gap_probability = 0.3;
  s.traffic.vehicles_per_km = 5.0;
  s.traffic.pedestrians_per_km = 6.0;
  s.traffic.parked_per_km = 15.0;
  s.trajectory.cruise_speed_mps = 12.0;
  // A geodetic-class five-system receiver: the reference case for RTK consistency checks.
  s.gnss.systems = {"G", "R", "E", "C", "J"};
  return s;
}

Scenario tunnel() {
  Scenario s;
  s.name = "tunnel";
  s.trajectory.stop_every = 4;
  s.trajectory.tunnel.enabled = true;
  s.trajectory.tunnel.start_s = 30.0;
  s.trajectory.tunnel.duration_s = 10.0;
  // East along the street through the origin (the tunnel lies on it), then loops around the
  // middle of the grid that never come back to that street.
  const int m = s.city.streets_ns / 2;
  std::vector<Eigen::Vector2i> route = {{m - 3, m}, {m + 2, m}};
  for (int loop = 0; loop < 3; ++loop)
    for (const Eigen::Vector2i& c : {Eigen::Vector2i(m + 2, m + 2), Eigen::Vector2i(m - 2, m + 2),
                                    Eigen::Vector2i(m - 2, m - 2), Eigen::Vector2i(m + 2, m - 2)})
      route.push_back(c);
  s.trajectory.waypoints = laneRoute(StreetGrid(s.city), route, s.trajectory);
  return s;
}

Scenario denseTraffic() {
  Scenario s;
  s.name = "dense-traffic";
  s.traffic.vehicles_per_km = 45.0;
  s.traffic.pedestrians_per_km = 120.0;
  s.traffic.parked_per_km = 70.0;
  s.trajectory.cruise_speed_mps = 8.0;
  s.trajectory.stop_every = 1;  // waits at every crossing while the cross traffic flows
  s.trajectory.stop_duration_s = 12.0;
  return s;
}

}  // namespace

std::vector<std::string> builtinScenarioNames() { return {"urban-canyon", "open-sky", "tunnel", "dense-traffic"}; }

Scenario scenarioByName(const std::string& name) {
  if (name == "urban-canyon") return Scenario{};
  if (name == "open-sky") return openSky();
  if (name == "tunnel") return tunnel();
  if (name == "dense-traffic") return denseTraffic();
  throw UsageError("unknown scenario '" + name + "' (built-in: urban-canyon, open-sky, tunnel, dense-traffic)");
}

}  // namespace canyon::sim
