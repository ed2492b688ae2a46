#pragma once
// Reading solutions and truth trajectories for evaluation.
//  - RTKLIB .pos (lat/lon/height in deg or dms, or ECEF xyz columns; GPST or UTC time)
//  - dataset truth.csv (timestamp ns, ECEF pos, ECEF vel, quaternion, lat, lon, h)
//  - generic CSV of week,tow,lat,lon,h rows (e.g. UrbanNav groundTruth_TST.csv)
//  - canyon's own .csv output
// The kind is detected from the content. Errors as in common/diagnostics.h.
#include <string>
#include <vector>

#include "common/diagnostics.h"
#include "solution/solution.h"

namespace canyon {

std::vector<SolutionEpoch> readTrajectory(const std::string& path, Diagnostics& diag);

}  // namespace canyon
