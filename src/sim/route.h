#pragma once
// Routes on the street grid, turned into lane-level waypoints for the trajectory.
//
// A route is a sequence of crossings (i, j) of the grid (street i of the north-south set, street j
// of the east-west set), consecutive ones on a common street. The vehicle starts halfway between
// the first crossing and the next crossing along the first leg, and ends halfway between the last
// crossing and the one before it. It drives `lane_offset_m` right of the centre line (right-hand
// traffic); a turn's waypoint is the crossing of the two lane lines. Every `stop_every`-th crossing
// passed gets a stop waypoint before it: at the near edge of the crossing street, or just before
// the turn when turning there.
#include <vector>

#include <Eigen/Core>

#include "sim/scenario.h"
#include "sim/street_grid.h"

namespace canyon::sim {

/// Lane-level waypoints of a route of crossings. Throws std::invalid_argument when consecutive
/// crossings do not share a street or the route reverses.
std::vector<Waypoint> laneRoute(const StreetGrid& grid, const std::vector<Eigen::Vector2i>& crossings,
                                const TrajectorySpec& spec);

/// A random route (seed spec.route_seed) from the block west of the origin heading east, long
/// enough to keep driving for duration_s: straight on at half the crossings, else left or right,
/// never leaving the grid.
std::vector<Eigen::Vector2i> randomCrossings(const StreetGrid& grid, const TrajectorySpec& spec, double duration_s);

/// Lane-level waypoints of the random route, extended until the drive lasts beyond duration_s
/// (the route of a longer duration starts with the route of a shorter one).
std::vector<Waypoint> autoRoute(const StreetGrid& grid, const TrajectorySpec& spec, double duration_s);

}  // namespace canyon::sim
