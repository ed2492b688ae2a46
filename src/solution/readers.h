#pragma once
// Reading solutions and truth trajectories for evaluation. The kind is detected from the content:
//  - RTKLIB .pos: lat/lon/height in degrees or d m s, or ECEF x/y/z columns; time as
//    "yyyy/mm/dd hh:mm:ss.sss" or "week tow"; GPST, or UTC/JST when the column header says so.
//    Optional columns (Q, ns, sdn..sdun, age, ratio, velocity) are read when present.
//  - dataset truth.csv: header kTruthCsvHeader (timestamp ns, ECEF pos, ECEF vel, quaternion, lat,
//    lon, h); columns are mapped by name, so extra columns are allowed.
//  - generic CSV of week,tow,lat,lon,h rows without header (e.g. UrbanNav groundTruth_TST.csv).
//  - canyon's own .csv output (header kSolutionCsvHeader, see writers.h).
// Formats without a quality column (truth.csv, week/tow CSV, .pos rows without Q) give
// Quality::Single; epochs keep the file's order.
//
// Errors as in common/diagnostics.h: an empty, binary or unrecognised file throws
// InputError(file, line, reason); a damaged row is a Diagnostics warning and is skipped; more than
// 20 % damaged rows, or none intact, throws InputError naming the first damaged line.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostics.h"
#include "solution/solution.h"

namespace canyon {

/// Header line of a dataset's truth.csv. Columns: GPS time in ns since the GPS epoch; ECEF
/// position (m); ECEF velocity (m/s); attitude quaternion body -> ENU at the scenario origin
/// (w, x, y, z); latitude and longitude (deg); ellipsoidal height (m). The simulator writes it.
inline constexpr std::string_view kTruthCsvHeader =
    "#timestamp [ns],p_x,p_y,p_z,v_x,v_y,v_z,q_w,q_x,q_y,q_z,lat,lon,h";

/// One truth.csv row (no newline) for an epoch: pos, vel and q_enu_body as stored, lat/lon/h
/// computed from pos. 0.1 mm, 0.1 mm/s, 1e-9 and 1e-10 deg resolution.
std::string truthCsvRow(const SolutionEpoch& e);

enum class TrajectoryFormat { RtklibPos, TruthCsv, WeekTowCsv, CanyonCsv };
const char* trajectoryFormatName(TrajectoryFormat f);

struct Trajectory {
  TrajectoryFormat format = TrajectoryFormat::RtklibPos;
  std::vector<SolutionEpoch> epochs;
};

/// Reads a file; InputError also when it cannot be opened.
std::vector<SolutionEpoch> readTrajectory(const std::string& path, Diagnostics& diag);
/// Reads from a stream; `name` is the file name used in messages.
std::vector<SolutionEpoch> readTrajectory(std::istream& in, const std::string& name, Diagnostics& diag);
/// As readTrajectory, also telling which format was detected.
Trajectory readTrajectoryFile(std::istream& in, const std::string& name, Diagnostics& diag);
Trajectory readTrajectoryFile(const std::string& path, Diagnostics& diag);

}  // namespace canyon
