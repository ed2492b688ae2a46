#pragma once
// Internal to the solution module: one reader per trajectory format, given the file's lines.
// Each applies the damage policy of readers.h through RowTally.
#include <string>
#include <vector>

#include "solution/readers.h"
#include "solution/text_parse.h"

namespace canyon::detail {

/// RTKLIB .pos, with or without its '%' header (without one: lat/lon/height in degrees, GPST).
std::vector<SolutionEpoch> readRtklibPos(const std::vector<TextLine>& lines, const std::string& name,
                                         Diagnostics& diag);
/// A CSV whose first non-blank line names the columns: truth.csv or canyon's own .csv.
std::vector<SolutionEpoch> readNamedCsv(const std::vector<TextLine>& lines, TrajectoryFormat f,
                                        const std::string& name, Diagnostics& diag);
/// week,tow,lat,lon,h rows (extra columns ignored; an optional first line "week,..." skipped).
std::vector<SolutionEpoch> readWeekTowCsv(const std::vector<TextLine>& lines, const std::string& name,
                                          Diagnostics& diag);

/// Range checks shared by the readers; each returns an empty string or the reason.
std::string checkLatLonH(double lat_deg, double lon_deg, double h);
std::string checkEcef(const Eigen::Vector3d& p);
std::string checkWeekTow(double week, double tow);

}  // namespace canyon::detail
