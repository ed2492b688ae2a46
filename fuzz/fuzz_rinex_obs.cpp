// libFuzzer entry for the RINEX observation reader.
//
// Any input must either read or throw InputError: no crash, no hang, no sanitizer report. What
// reads must also survive the writer, and the written file must read back without a warning
// and with the same epochs and satellites, which checks the reader and writer against each other.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "gnss/rinex_obs.h"

namespace {

bool sameShape(const canyon::gnss::ObsData& a, const canyon::gnss::ObsData& b) {
  if (a.epochs.size() != b.epochs.size()) return false;
  for (std::size_t i = 0; i < a.epochs.size(); ++i) {
    const auto &ea = a.epochs[i], &eb = b.epochs[i];
    if (ea.time != eb.time || ea.flag != eb.flag || ea.sats.size() != eb.sats.size()) return false;
    for (std::size_t k = 0; k < ea.sats.size(); ++k) {
      const auto &sa = ea.sats[k], &sb = eb.sats[k];
      if (sa.sat != sb.sat || sa.signals.size() != sb.signals.size()) return false;
      for (const auto& s : sa.signals) {
        const auto* t = sb.find(s.band, s.attr);
        if (t == nullptr || t->lli != s.lli || t->ssi != s.ssi) return false;
      }
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  canyon::Diagnostics diag;
  canyon::gnss::ObsData obs;
  try {
    obs = canyon::gnss::readRinexObs(in, "fuzz.obs", diag);
  } catch (const canyon::InputError&) {
    return 0;
  }
  std::ostringstream out;
  canyon::gnss::writeRinexObs(out, obs);
  std::istringstream back(out.str());
  canyon::Diagnostics diag2;
  const canyon::gnss::ObsData again = canyon::gnss::readRinexObs(back, "fuzz-written.obs", diag2);
  if (diag2.count() != 0 || !sameShape(obs, again)) __builtin_trap();
  return 0;
}
