#pragma once
// The GNSS part of a dataset folder, DIR/gnss/:
//   nav.rnx    RINEX 3.04 mixed navigation: the scenario's nav_file (records of the selected
//              systems) or the nominal constellations (gnss_constellation.h)
//   rover.obs  RINEX 3.04, the antenna on the vehicle, gnss.rate_hz
//   base.obs   RINEX 3.04, the reference station in the open, gnss.base_rate_hz
//   sky.csv    #timestamp [ns],sat,elevation_deg,azimuth_deg,state,tracked,cn0_dbhz,
//              multipath_m,nlos_excess_m : one row per epoch and rover satellite above the
//              horizon with an ephemeris; state LOS | NLOS | blocked; multipath is the first
//              signal's code multipath, nlos_excess the reflected signal's extra path
// The observations are computed from the navigation data as read back from nav.rnx, so that
// they agree with what any reader of that file computes to the precision of the file.
// Clocks: the rover starts at clock.bias_s / drift_sps, the base at -0.5 times those.
#include <cstddef>
#include <string>

#include "gnss/ephemeris.h"
#include "sim/dataset_writer.h"
#include "sim/world.h"

namespace canyon::sim {

struct GnssStats {
  std::size_t rover_epochs = 0, base_epochs = 0;
  std::size_t satellites = 0;        ///< with an ephemeris for the selected systems
  double mean_above_mask = 0.0;      ///< rover satellites above the elevation mask per epoch
  double mean_tracked = 0.0;         ///< rover satellites with observations per epoch
  double los_share = 0.0, nlos_share = 0.0, blocked_share = 0.0;  ///< of those above the mask
  double multipath_rms_m = 0.0;      ///< code multipath of tracked LOS signals (first signal)
  double nlos_excess_mean_m = 0.0;   ///< mean extra path of tracked NLOS signals
  double lli_per_sat_min = 0.0;      ///< LLI flags per tracked satellite-minute (rover, any signal)
};

/// The navigation data used: the scenario's file (InputError if unreadable or without records
/// for the time span) or the nominal constellations, filtered to the scenario's systems.
gnss::NavData scenarioNav(const World& world);
/// Writes the navigation data as RINEX 3.04 into `text` and returns it as read back.
gnss::NavData roundTripNav(const gnss::NavData& nav, std::string& text);

GnssStats writeGnss(const World& world, const std::string& dir, const ProgressFn& progress = {});

}  // namespace canyon::sim
