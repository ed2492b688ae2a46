#include "gnss/single_difference.h"

#include <cmath>
#include <cstring>

#include "common/geodesy.h"
#include "gnss/atmosphere.h"
#include "gnss/satellite_state.h"
#include "gnss/spp_range_model.h"

namespace canyon::gnss {

BaseAligner::BaseAligner(const std::vector<ObsEpoch>& base, double tol, double max_age)
    : base_(base), tol_(tol), max_age_(max_age) {}

const ObsEpoch* BaseAligner::pair(GpsTime t, double& age_s) {
  // Advance to the last base epoch not later than t + tol (epochs are in time order).
  while (next_ < base_.size() && base_[next_].time - t <= tol_) ++next_;
  if (next_ == 0) return nullptr;
  const ObsEpoch& b = base_[next_ - 1];
  age_s = t - b.time;
  if (std::abs(age_s) <= tol_) age_s = 0.0;
  return age_s <= max_age_ ? &b : nullptr;
}

const char* attributePreference(System sys, char band) {
  switch (sys) {
    case System::GPS:
      if (band == '1') return "CWPXSL";
      if (band == '2') return "WLXSCP";
      return "QXI";
    case System::QZS:
      if (band == '1') return "CXSLZ";
      if (band == '2') return "LXS";
      return "QXI";
    case System::GAL:
      if (band == '1') return "CXBA";
      return "QXI";
    case System::BDS:
      return "IXQDP";
    case System::GLO:
      return "CP";
    default:
      return "CXQIPW";
  }
}

namespace {

// Code and phase of a band in one satellite, with the preferred attribute present in both.
bool pickSignal(const SatObs& r, const SatObs& b, char band, const SignalObs*& rs, const SignalObs*& bs) {
  for (const char* a = attributePreference(r.sat.sys, band); *a; ++a) {
    rs = r.find(band, *a);
    bs = b.find(band, *a);
    if (rs && bs && std::isfinite(rs->code_m) && std::isfinite(bs->code_m) && std::isfinite(rs->phase_cyc) &&
        std::isfinite(bs->phase_cyc) && rs->phase_cyc != 0.0 && bs->phase_cyc != 0.0)
      return true;
  }
  return false;
}

}  // namespace

SdEpoch singleDifferences(const ObsEpoch& rover, const ObsEpoch& base, double age_s, const NavData& nav,
                          const Eigen::Vector3d& base_pos, const Eigen::Vector3d& rover_apriori, const SdOptions& opt) {
  SdEpoch out;
  out.time = rover.time;
  out.age_s = age_s;
  const Geodetic g_r = ecefToGeodetic(rover_apriori), g_b = ecefToGeodetic(base_pos);
  for (const SatObs& r : rover.sats) {
    if (!(opt.systems_mask & (1u << systemIndex(r.sat.sys)))) continue;
    const SatObs* b = base.find(r.sat);
    if (!b) continue;
    auto pr = prepareSatellite(r, rover.time, nav);
    auto pb = prepareSatellite(*b, base.time, nav);
    if (!pr || !pb) continue;
    const AzEl ae_r = azimuthElevation(rover_apriori, pr->state.pos);
    if (ae_r.el < opt.elevation_mask_deg * kDeg) continue;
    const AzEl ae_b = azimuthElevation(base_pos, pb->state.pos);
    const double tropo_sd =
        opt.use_tropo ? tropoDelay(rover.time, g_r, ae_r) - tropoDelay(base.time, g_b, ae_b) : 0.0;
    // The base's range at the rover epoch: a stale base (age > 0) is moved along by its range rate.
    const double base_range = geometricRange(pb->state.pos, base_pos);
    const double base_rate = geometricRangeRate(pb->state.pos, pb->state.vel, base_pos, Eigen::Vector3d::Zero()) -
                             kSpeedOfLight * pb->state.clock_drift;
    char bands[8] = {};
    int nb = 0;
    for (const auto& s : r.signals)
      if (nb < 7 && !std::strchr(bands, s.band)) bands[nb++] = s.band;
    for (int i = 0; i < nb; ++i) {
      const SignalObs *rs = nullptr, *bs = nullptr;
      if (!pickSignal(r, *b, bands[i], rs, bs)) continue;
      if (opt.cn0_mask_dbhz > 0.0 && std::isfinite(rs->cn0_dbhz) && rs->cn0_dbhz < opt.cn0_mask_dbhz) continue;
      SignalSd sd;
      sd.sat = r.sat;
      sd.band = rs->band;
      sd.attr = rs->attr;
      sd.freq_hz = signalFrequency(r.sat, *rs, pr->state.freq_channel);
      if (!(sd.freq_hz > 0.0)) continue;
      sd.wavelength_m = kSpeedOfLight / sd.freq_hz;
      // Satellite clock: dt_s at the two transmission times differs by drift * (t_tx,r - t_tx,b).
      const double sat_clk = kSpeedOfLight * (pr->state.clock_s - pb->state.clock_s);
      const double base_code = bs->code_m + base_rate * age_s;
      const double base_phase_m = bs->phase_cyc * sd.wavelength_m + base_rate * age_s;
      sd.code_m = (rs->code_m - base_code) + sat_clk - tropo_sd;
      sd.phase_m = (rs->phase_cyc * sd.wavelength_m - base_phase_m) + sat_clk - tropo_sd;
      sd.rover_code_m = rs->code_m;
      sd.rover_phase_cyc = rs->phase_cyc;
      sd.base_code_m = bs->code_m;
      sd.base_phase_cyc = bs->phase_cyc;
      sd.rover_doppler_hz = rs->doppler_hz;
      sd.cn0_dbhz = rs->cn0_dbhz;
      sd.rover_lli = (rs->lli & 1) != 0;
      sd.base_lli = (bs->lli & 1) != 0;
      sd.el = ae_r.el;
      sd.az = ae_r.az;
      sd.sat_pos_rover = pr->state.pos;
      sd.sat_vel = pr->state.vel;
      sd.sat_clock_drift_mps = kSpeedOfLight * pr->state.clock_drift;
      sd.base_range_m = base_range + base_rate * age_s;
      sd.sat_variance_m2 = pr->state.variance_m2;
      out.signals.push_back(sd);
    }
  }
  return out;
}

}  // namespace canyon::gnss
