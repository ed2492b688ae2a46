#pragma once
// Everything a simulation run is made of, built once from the scenario: the resolved scenario
// (automatic route written into trajectory.waypoints), the world frame, streets, city boxes,
// ego trajectory, traffic and sensor calibration. The sensor synthesisers (IMU, cameras, and
// the GNSS part, which reads city, trajectory, frame and scenario.gnss from here) take a World.
#include <cstdint>

#include "common/calibration.h"
#include "common/time.h"
#include "sim/city_model.h"
#include "imu/earth_model.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"
#include "sim/traffic.h"
#include "sim/trajectory.h"

namespace canyon::sim {

struct World {
  Scenario scenario;       ///< as used: waypoints resolved
  uint64_t seed = 0;       ///< run seed (sensor noise)
  GpsTime start;           ///< GPS time of t = 0
  imu::LocalLevelFrame frame;
  StreetGrid grid;
  CityModel city;          ///< buildings and tunnel
  VehicleTrajectory trajectory;
  Traffic traffic;
  Calibration calibration; ///< cameras (T_b_c), IMU noise, GNSS lever arm
  Eigen::Vector3d base_station_ecef = Eigen::Vector3d::Zero();  ///< m, reference antenna

  /// GPS time of scenario time t (s since the start), rounded to the nanosecond.
  GpsTime timeAt(double t_s) const;
  /// Truth of the GNSS antenna (ECEF position, m) at scenario time t.
  Eigen::Vector3d antennaEcef(double t_s) const;
};

/// Throws std::invalid_argument (or InputError for unreadable cutouts) for scenarios that cannot
/// be built, e.g. waypoints too close for the turns.
World buildWorld(const Scenario& scenario, uint64_t seed);

}  // namespace canyon::sim
