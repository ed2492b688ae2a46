#pragma once
// Solution writers. The format follows the output file's extension (see formatForPath).
//  .pos  RTKLIB position format (GPST, lat/lon deg, height m, Q, ns, sdn/sde/sdu/sdne/sdeu/sdun, age, ratio)
//  .csv  every state field, header row
//  .nmea GGA + RMC sentences (UTC)
//  .tum  "t x y z qx qy qz qw" in the local ENU frame at the first epoch (t in GPS seconds)
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "solution/solution.h"

namespace canyon {

enum class SolutionFormat { Pos, Csv, Nmea, Tum };

/// nullopt for an unknown extension.
std::optional<SolutionFormat> formatForPath(const std::string& path);

/// Streams epochs to a file as they are produced (causal processing writes as it goes).
class SolutionWriter {
 public:
  virtual ~SolutionWriter() = default;
  virtual void write(const SolutionEpoch& e) = 0;
  virtual void finish() {}
};

/// Opens `path` for the format of its extension. Throws UsageError for an unknown extension and
/// std::runtime_error if the file cannot be created.
std::unique_ptr<SolutionWriter> makeSolutionWriter(const std::string& path, const SolutionInfo& info);
std::unique_ptr<SolutionWriter> makeSolutionWriter(std::ostream& out, SolutionFormat f, const SolutionInfo& info);

/// NMEA checksum-terminated sentence from a body between '$' and '*'.
std::string nmeaSentence(const std::string& body);

}  // namespace canyon
