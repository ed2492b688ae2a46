#include "pipeline/gnss_inputs.h"

#include "gnss/rinex_nav.h"
#include "gnss/rinex_obs.h"

namespace canyon::pipeline {

GnssInputs loadGnssInputs(const SolveConfig& cfg, Diagnostics& diag) {
  if (cfg.input.rover.empty()) throw UsageError("no rover observations: give --rover FILE or --dataset DIR");
  if (cfg.input.nav.empty()) throw UsageError("no navigation data: give --nav FILE (may be repeated)");
  if (cfg.mode != "spp" && cfg.input.base.empty())
    throw UsageError("mode " + cfg.mode + " needs base observations: give --base FILE");
  GnssInputs in;
  in.rover = gnss::readRinexObs(cfg.input.rover, diag);
  if (!cfg.input.base.empty() && cfg.mode != "spp") in.base = gnss::readRinexObs(cfg.input.base, diag);
  for (const auto& f : cfg.input.nav) in.nav.merge(gnss::readRinexNav(f, diag));
  in.nav.sortAndDedup();
  if (in.nav.kepler.empty() && in.nav.glonass.empty())
    throw InputError(cfg.input.nav.front(), 0, "no usable ephemeris records in the navigation data");
  return in;
}

}  // namespace canyon::pipeline
