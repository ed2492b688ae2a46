#pragma once
// RINEX navigation files: reading versions 2 (GPS 'N', GLONASS 'G', BeiDou/Galileo/QZSS variants
// as written by common converters) and 3.0x (mixed or single system); writing 3.04 mixed.
// Error policy as in rinex_obs.h: unusable file -> InputError; damaged record -> warning, skipped.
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
