#include "gnss/cmp.h"

#include <algorithm>
#include <cmath>

#include "common/geodesy.h"

namespace canyon::gnss {

double signalWavelength(SatId sat, char band, const std::map<int, int>& glonass_channels) {
  int k = 0;
  if (sat.sys == System::GLO && (band == '1' || band == '2')) {
    const auto it = glonass_channels.find(sat.prn);
    if (it == glonass_channels.end()) return kNaN;
    k = it->second;
  }
  const double f = carrierFrequency(sat.sys, band, k);
  return f > 0.0 ? kSpeedOfLight / f : kNaN;
}

double codeMinusPhase(double code_m, double phase_cyc, double wavelength_m) {
  if (!std::isfinite(code_m) || !std::isfinite(phase_cyc) || !std::isfinite(wavelength_m) ||
      code_m == 0.0 || phase_cyc == 0.0)
    return kNaN;
  return code_m - wavelength_m * phase_cyc;
}

std::vector<CmpObs> codeMinusPhase(const ObsEpoch& epoch,
                                   const std::map<int, int>& glonass_channels) {
  std::vector<CmpObs> out;
  for (const SatObs& s : epoch.sats) {
    for (const SignalObs& o : s.signals) {
      const double c = codeMinusPhase(o.code_m, o.phase_cyc,
                                      signalWavelength(s.sat, o.band, glonass_channels));
      if (std::isfinite(c)) out.push_back({s.sat, o.band, o.attr, c, kNaN});
    }
  }
  return out;
}

void differenceCmp(const std::vector<CmpObs>& prev, std::vector<CmpObs>& cur,
                   const std::vector<SignalKey>& new_arc) {
  for (CmpObs& c : cur) {
    const SignalKey key{c.sat, c.band, c.attr};
    c.dcmp_m = kNaN;
    if (std::find(new_arc.begin(), new_arc.end(), key) != new_arc.end()) continue;
    const auto it = std::find_if(prev.begin(), prev.end(), [&](const CmpObs& p) {
      return p.sat == c.sat && p.band == c.band && p.attr == c.attr;
    });
    if (it != prev.end()) c.dcmp_m = c.cmp_m - it->cmp_m;
  }
}

}  // namespace canyon::gnss
