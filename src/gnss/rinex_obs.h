#pragma once
// RINEX observation files: reading versions 2.10/2.11 and 3.02-3.05, writing 3.04.
//
// Reading policy (docs/cli.md): an unusable file throws InputError naming file, line and reason;
// a damaged epoch (bad numbers, impossible satellite count, truncated record) is reported through
// Diagnostics and skipped, and reading resumes at the next epoch header. If more than
// kMaxDamagedShare of the epochs are damaged, the file counts as unusable.
#include <iosfwd>
#include <string>

#include "common/diagnostics.h"
#include "gnss/observation.h"

namespace canyon::gnss {

inline constexpr double kMaxDamagedShare = 0.2;

ObsData readRinexObs(const std::string& path, Diagnostics& diag);
/// Same, from a stream; `name` is used in messages.
ObsData readRinexObs(std::istream& in, const std::string& name, Diagnostics& diag);

/// Writes RINEX 3.04. Throws std::runtime_error if the file cannot be written.
void writeRinexObs(const std::string& path, const ObsData& data);
void writeRinexObs(std::ostream& out, const ObsData& data);

}  // namespace canyon::gnss
