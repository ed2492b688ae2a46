#include "gnss/observation.h"

#include <algorithm>

namespace canyon::gnss {

const SignalObs* SatObs::find(char band, char attr) const {
  for (const auto& s : signals)
    if (s.band == band && (attr == 0 || s.attr == attr)) return &s;
  return nullptr;
}

const SatObs* ObsEpoch::find(SatId s) const {
  auto it = std::find_if(sats.begin(), sats.end(), [&](const SatObs& o) { return o.sat == s; });
  return it == sats.end() ? nullptr : &*it;
}

}  // namespace canyon::gnss
