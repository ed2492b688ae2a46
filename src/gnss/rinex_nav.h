#pragma once
// RINEX navigation files: reading versions 2 (GPS 'N', GLONASS 'G', BeiDou/Galileo/QZSS variants
// as written by common converters) and 3.0x (mixed or single system); writing 3.04 mixed.
// Error policy as in rinex_obs.h: unusable file -> InputError; damaged record -> warning, skipped
// up to the next record start; more than 20 % of the records damaged -> InputError.
// Reading: records come in file order with duplicates kept (call NavData::sortAndDedup() after
// merging files); toc/toe/ttr are converted to GPST (BDT + 14 s; GLONASS epochs are UTC);
// SBAS and IRNSS records are skipped and counted in NavData::skipped_records. RINEX 4 is refused.
// Writing: 3.04 mixed, GPS/Galileo/BeiDou/QZSS/GLONASS records in the order of NavData, each
// number as a 19-column E field with 12 decimals (read -> write -> read keeps every field to
// that precision; epochs are whole seconds in RINEX 3). The header date (PGM / RUN BY / DATE) is
// the earliest record epoch in UTC, not the time of writing: same records, same bytes.
#include <iosfwd>
#include <string>

#include "common/diagnostics.h"
#include "gnss/ephemeris.h"

namespace canyon::gnss {

NavData readRinexNav(const std::string& path, Diagnostics& diag);
NavData readRinexNav(std::istream& in, const std::string& name, Diagnostics& diag);

void writeRinexNav(const std::string& path, const NavData& nav);
void writeRinexNav(std::ostream& out, const NavData& nav);

}  // namespace canyon::gnss
