#include "sim/gnss_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "gnss/rinex_nav.h"
#include "gnss/rinex_obs.h"
#include "sim/gnss_constellation.h"
#include "sim/gnss_receiver.h"

namespace canyon::sim {
namespace fs = std::filesystem;
namespace {

bool selected(const GnssSpec& g, gnss::System s) {
  const std::string c(1, gnss::systemChar(s));
  return std::find(g.systems.begin(), g.systems.end(), c) != g.systems.end();
}

void writeText(const fs::path& p, const char* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary);
  if (!out) throw InputError(p.string(), 0, "cannot write");
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) throw InputError(p.string(), 0, "error writing");
}

void writeSky(const fs::path& p, const std::vector<SkyRow>& rows) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "#timestamp [ns],sat,elevation_deg,azimuth_deg,state,tracked,cn0_dbhz,multipath_m,nlos_excess_m\n");
  for (const SkyRow& r : rows)
    fmt::format_to(std::back_inserter(b), "{},{},{:.3f},{:.3f},{},{},{:.2f},{:.4f},{:.3f}\n", r.t_ns,
                   r.sat.toString(), r.el / kDeg, r.az / kDeg, skyStateName(r.state), r.tracked ? 1 : 0, r.cn0_dbhz,
                   r.multipath_m, r.excess_m);
  writeText(p, b.data(), b.size());
}

GnssStats statistics(const World& world, const ReceiverOutput& rover, const ReceiverOutput& base,
                     std::size_t satellites) {
  GnssStats s;
  s.rover_epochs = rover.obs.epochs.size();
  s.base_epochs = base.obs.epochs.size();
  s.satellites = satellites;
  const double mask = world.scenario.gnss.elevation_mask_deg * kDeg;
  std::size_t above = 0, los = 0, nlos = 0, tracked = 0, mp_n = 0, ex_n = 0;
  double mp2 = 0.0, ex = 0.0;
  for (const SkyRow& r : rover.sky) {
    if (r.el < mask) continue;
    ++above;
    if (r.state == SkyState::LOS) ++los;
    if (r.state == SkyState::NLOS) ++nlos;
    if (!r.tracked) continue;
    ++tracked;
    if (r.state == SkyState::LOS) {
      mp2 += r.multipath_m * r.multipath_m;
      ++mp_n;
    } else if (r.state == SkyState::NLOS) {
      ex += r.excess_m;
      ++ex_n;
    }
  }
  std::size_t lli = 0, sat_epochs = 0;
  for (const auto& e : rover.obs.epochs) {
    sat_epochs += e.sats.size();
    for (const auto& so : e.sats)
      lli += std::any_of(so.signals.begin(), so.signals.end(), [](const gnss::SignalObs& o) { return o.lli & 1; });
  }
  const double n_ep = std::max<double>(1.0, static_cast<double>(s.rover_epochs));
  s.mean_above_mask = static_cast<double>(above) / n_ep;
  s.mean_tracked = static_cast<double>(sat_epochs) / n_ep;
  if (above > 0) {
    s.los_share = static_cast<double>(los) / static_cast<double>(above);
    s.nlos_share = static_cast<double>(nlos) / static_cast<double>(above);
    s.blocked_share = 1.0 - s.los_share - s.nlos_share;
  }
  if (mp_n > 0) s.multipath_rms_m = std::sqrt(mp2 / static_cast<double>(mp_n));
  if (ex_n > 0) s.nlos_excess_mean_m = ex / static_cast<double>(ex_n);
  const double sat_minutes = static_cast<double>(sat_epochs) / world.scenario.gnss.rate_hz / 60.0;
  if (sat_minutes > 0.0) s.lli_per_sat_min = static_cast<double>(lli) / sat_minutes;
  return s;
}

}  // namespace

gnss::NavData scenarioNav(const World& world) {
  const GnssSpec& g = world.scenario.gnss;
  gnss::NavData nav;
  if (g.nav_file.empty()) {
    nav = nominalConstellations(g.systems, world.start, world.scenario.duration_s);
  } else {
    Diagnostics diag;
    nav = gnss::readRinexNav(g.nav_file, diag);
    nav.sortAndDedup();
    if (!nav.gps_iono.valid) nav.gps_iono = defaultKlobuchar();  // the truth the receivers see
  }
  std::erase_if(nav.kepler, [&](const gnss::KeplerEphemeris& e) { return !selected(g, e.sat.sys); });
  std::erase_if(nav.glonass, [&](const gnss::GlonassEphemeris& e) { return !selected(g, e.sat.sys); });
  if (nav.kepler.empty() && nav.glonass.empty())
    throw InputError(g.nav_file.empty() ? "scenario" : g.nav_file, 0,
                     "no navigation records for the scenario's systems");
  return nav;
}

gnss::NavData roundTripNav(const gnss::NavData& nav, std::string& text) {
  std::ostringstream out;
  gnss::writeRinexNav(out, nav);
  text = out.str();
  std::istringstream in(text);
  Diagnostics diag;
  return gnss::readRinexNav(in, "nav.rnx", diag);
}

GnssStats writeGnss(const World& world, const std::string& dir, const ProgressFn& progress) {
  const fs::path out = fs::path(dir) / "gnss";
  fs::create_directories(out);
  const GnssSpec& g = world.scenario.gnss;

  std::string nav_text;
  const gnss::NavData nav = roundTripNav(scenarioNav(world), nav_text);
  writeText(out / "nav.rnx", nav_text.data(), nav_text.size());

  ReceiverSetup rover{"rover", true, g.rate_hz, g.clock.bias_s, g.clock.drift_sps};
  ReceiverSetup base{"base", false, g.base_rate_hz > 0.0 ? g.base_rate_hz : g.rate_hz, -0.5 * g.clock.bias_s,
                     -0.5 * g.clock.drift_sps};
  const ReceiverOutput r = simulateReceiver(world, nav, rover, progress);
  const ReceiverOutput b = simulateReceiver(world, nav, base, progress);
  gnss::writeRinexObs((out / "rover.obs").string(), r.obs);
  gnss::writeRinexObs((out / "base.obs").string(), b.obs);
  writeSky(out / "sky.csv", r.sky);

  std::vector<gnss::SatId> sats;
  for (const auto& e : nav.kepler) sats.push_back(e.sat);
  for (const auto& e : nav.glonass) sats.push_back(e.sat);
  std::sort(sats.begin(), sats.end());
  sats.erase(std::unique(sats.begin(), sats.end()), sats.end());
  return statistics(world, r, b, sats.size());
}

}  // namespace canyon::sim
