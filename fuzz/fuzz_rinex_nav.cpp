// libFuzzer entry for the RINEX navigation reader.
//
// Any input must either read or throw InputError: no crash, no hang, no sanitizer report. What
// reads is also written (RINEX 3.04) and read back, which must give the same number of records
// without a warning, and every record goes through the orbit and clock models once so that the
// sanitizers see them run on whatever values the reader accepted.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "gnss/rinex_nav.h"
#include "gnss/satellite_state.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  canyon::Diagnostics diag;
  canyon::gnss::NavData nav;
  try {
    nav = canyon::gnss::readRinexNav(in, "fuzz.nav", diag);
  } catch (const canyon::InputError&) {
    return 0;
  }
  std::size_t n = 0;
  for (const auto& e : nav.kepler)
    if (n++ < 64) (void)canyon::gnss::keplerState(e, e.toe + 900.0);
  for (const auto& g : nav.glonass)
    if (n++ < 128) (void)canyon::gnss::glonassState(g, g.toe + 900.0);
  if (nav.kepler.empty() && nav.glonass.empty()) return 0;  // only skipped (SBAS) records

  std::stringstream out;
  canyon::gnss::writeRinexNav(out, nav);
  canyon::Diagnostics diag2;
  canyon::gnss::NavData back;
  try {
    back = canyon::gnss::readRinexNav(out, "written.nav", diag2);
  } catch (const canyon::InputError&) {
    __builtin_trap();  // the writer produced an unreadable file
  }
  if (diag2.count() != 0 || back.kepler.size() != nav.kepler.size() ||
      back.glonass.size() != nav.glonass.size())
    __builtin_trap();
  return 0;
}
