#pragma once
// Builds the boxes of the city model: procedural buildings on the blocks of the street grid
// (each block cut into a grid of lots; a lot gets a building of random height unless it is left
// as a gap), explicitly listed buildings, and the walls and roof of a tunnel over a stretch of
// the drive.
#include <vector>

#include "sim/city_model.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"
#include "sim/trajectory.h"

namespace canyon::sim {

/// Number of facade texture variants the renderer has.
inline constexpr int kFacadeVariants = 4;

std::vector<CityBox> buildBuildings(const CitySpec& city, const StreetGrid& grid);

/// Tunnel walls (at +-kTunnelHalfWidth_m of the path, outside its lane) and roof over the path
/// driven between tunnel.start_s and start_s + duration_s, in chunks of at most 8 m that follow
/// the path. Empty when the tunnel is disabled.
std::vector<CityBox> buildTunnel(const TunnelSpec& tunnel, const VehicleTrajectory& traj, double lane_offset_m);

inline constexpr double kTunnelHalfWidth_m = 5.25;  ///< m, centre line to the inner wall face

}  // namespace canyon::sim
