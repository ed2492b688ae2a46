#include "sim/world.h"

#include <cmath>

#include "sim/camera_mount.h"
#include "sim/city_builder.h"
#include "sim/imu_synth.h"
#include "sim/route.h"

namespace canyon::sim {

GpsTime World::timeAt(double t_s) const { return GpsTime{start.ns + static_cast<int64_t>(std::llround(t_s * 1e9))}; }

Eigen::Vector3d World::antennaEcef(double t_s) const {
  const BodyState b = trajectory.at(t_s);
  return frame.toEcef(b.p_w_b + b.R_w_b * scenario.gnss.antenna_lever_arm_b);
}

World buildWorld(const Scenario& scenario, uint64_t seed) {
  World w;
  w.scenario = scenario;
  w.seed = seed;
  w.start = scenario.startTime();
  const auto& o = scenario.origin;
  w.frame = imu::LocalLevelFrame(Geodetic{o.lat_deg * kDeg, o.lon_deg * kDeg, o.h_m});
  w.grid = StreetGrid(scenario.city);
  auto& traj = w.scenario.trajectory;
  if (traj.waypoints.empty())
    traj.waypoints = autoRoute(w.grid, traj, scenario.duration_s);
  w.trajectory = VehicleTrajectory(traj);

  std::vector<CityBox> boxes = buildBuildings(scenario.city, w.grid);
  const std::vector<CityBox> tunnel = buildTunnel(traj.tunnel, w.trajectory, traj.lane_offset_m);
  boxes.insert(boxes.end(), tunnel.begin(), tunnel.end());
  w.city = CityModel(std::move(boxes));
  w.traffic = Traffic(scenario.traffic, w.grid, w.city, w.trajectory, scenario.duration_s);

  w.calibration.cameras = stereoCalibration(scenario.camera);
  w.calibration.imu = imuCalibration(scenario.imu);
  w.calibration.lever_arm_b = scenario.gnss.antenna_lever_arm_b;

  const auto& bs = scenario.base_station;
  const double az = bs.azimuth_deg * kDeg;
  w.base_station_ecef = w.frame.toEcef({bs.baseline_m * std::sin(az), bs.baseline_m * std::cos(az), bs.height_m});
  return w;
}

}  // namespace canyon::sim
