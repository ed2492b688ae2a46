#pragma once
// Solution writers. The format follows the output file's extension (see formatForPath).
//  .pos  RTKLIB position format (GPST, lat/lon deg, height m, Q, ns, sdn/sde/sdu/sdne/sdeu/sdun, age,
//        ratio), byte-compatible with RTKLIB 2.4.3 rnx2rtkp output so that pos2kml and rtkplot read
//        it. Standard deviations are of the ENU covariance; the off-diagonals use RTKLIB's signed
//        square root sign(c)*sqrt(|c|). Velocity is not written (see .csv).
//  .csv  every state field, header row kSolutionCsvHeader; empty fields where a value is absent
//        (velocity without has_velocity, attitude without has_attitude).
//  .nmea RMC + GGA sentences per epoch (UTC, CRLF; RMC first so that GGA has a date). GGA altitude is the ellipsoidal height with a geoid
//        separation of 0 (no geoid model here), so altitude + separation is exact.
//  .tum  "t x y z qx qy qz qw" in the local ENU frame at the first epoch (t in GPS seconds);
//        epochs without a solution (Quality::None) are skipped, identity attitude if none.
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "solution/solution.h"

namespace canyon {

enum class SolutionFormat { Pos, Csv, Nmea, Tum };

/// nullopt for an unknown extension (matched case-insensitively: .pos .csv .nmea .tum).
std::optional<SolutionFormat> formatForPath(const std::string& path);

/// Streams epochs to a file as they are produced (causal processing writes as it goes).
class SolutionWriter {
 public:
  virtual ~SolutionWriter() = default;
  virtual void write(const SolutionEpoch& e) = 0;
  /// Flushes; the file writers throw std::runtime_error if anything failed to reach the disk.
  virtual void finish() {}
};

/// Opens `path` for the format of its extension. Throws UsageError for an unknown extension and
/// std::runtime_error if the file cannot be created.
std::unique_ptr<SolutionWriter> makeSolutionWriter(const std::string& path, const SolutionInfo& info);
/// Writes to a caller-owned stream, which must outlive the writer.
std::unique_ptr<SolutionWriter> makeSolutionWriter(std::ostream& out, SolutionFormat f, const SolutionInfo& info);

/// Header row of canyon's .csv output; readTrajectory recognises it and maps columns by name.
inline constexpr std::string_view kSolutionCsvHeader =
    "gps_week,gps_tow_s,gps_time_ns,x_m,y_m,z_m,lat_deg,lon_deg,h_m,vx_mps,vy_mps,vz_mps,"
    "sde_m,sdn_m,sdu_m,sden_m,sdeu_m,sdnu_m,quality,num_sats,ratio,num_fixed,age_s,gdop,"
    "clock_drift_mps,qw,qx,qy,qz";

/// NMEA checksum-terminated sentence from a body between '$' and '*': "$BODY*HH" (no CRLF).
std::string nmeaSentence(const std::string& body);

/// GGA fix quality for a solution quality: fixed 4, float 5, single 1, dgnss and sbas 2,
/// ppp 3 (as RTKLIB writes it), dead reckoning 6, none 0.
int ggaFixQuality(Quality q);

/// One $GPGGA / $GPRMC sentence for an epoch (no CRLF). Time is UTC rounded to 10 ms.
std::string nmeaGga(const SolutionEpoch& e);
std::string nmeaRmc(const SolutionEpoch& e);

}  // namespace canyon
