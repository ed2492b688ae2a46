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
  // A low suburb: wide streets, bungalows behind front gardens. From the lane the roofs stay
  // below about 11 deg elevation (6 m - 1.85 m antenna over >= 22 m), so the sky above a 10 or
  // 15 deg mask is clear, as at an open-sky test site; low satellites still go NLOS or blocked.
  s.city.street_width_min_m = 28.0;
  s.city.street_width_max_m = 36.0;
  s.city.height_min_m = 3.0;
  s.city.height_max_m = 6.0;
  s.city.setback_m = 10.0;
  s.city.lot_min_m = 10.0;
  s.city.lot_max_m = 22.0;
  s.city.gap_probability = 0.3;
  s.city.streets.clear();  // no street canyon in the suburb
  s.traffic.vehicles_per_km = 5.0;
  s.traffic.pedestrians_per_km = 6.0;
  s.traffic.parked_per_km = 15.0;
  s.trajectory.cruise_speed_mps = 12.0;
  // A geodetic-class five-system receiver: the reference case for RTK consistency checks.
  s.gnss.systems = {"G", "R", "E", "C", "J"};
  // Its error budget under a clear sky (docs/simulator.md, "open-sky error budget"):
  //  - carrier noise 0.5 mm at 48 dB-Hz, the PLL thermal noise (lambda / 2 pi) sqrt(B / CN0)
  //    of a 17 Hz loop (the default 1.5 mm is a 150 Hz loop); with 1.5 mm the L1-L2 jumps of
  //    low satellites at 10 Hz cross RTKLIB's 5 cm geometry-free slip test every few seconds;
  //  - code / carrier multipath 0.3 m / 3 mm at 15 deg (a geodetic antenna's ground-plane
  //    rejection, half the vehicle patch antenna's 0.6 m / 4 mm);
  //  - C/N0 fading 1 dB: no foliage or facades scatter the signal (2.5 dB in the city);
  //  - random slips 0.01 per satellite-minute: a strong, unobstructed PLL hardly slips; slips
  //    and loss of lock come from the houses the low satellites pass behind.
  s.gnss.thermal_noise.carrier_sigma_m = 0.0005;
  s.gnss.multipath.code_sigma_m = 0.3;
  s.gnss.multipath.carrier_sigma_m = 0.003;
  s.gnss.thermal_noise.fading_db = 1.0;
  s.gnss.cycle_slips.rate_per_min = 0.01;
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
