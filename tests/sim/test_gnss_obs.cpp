// GNSS observation synthesis: the observations read back from RINEX agree with the error model
// (geometry from canyon's own orbit code, clocks, atmosphere, noise, NLOS delays), blocked
// satellites are absent, new arcs carry LLI, Doppler matches the phase rate, and the same seed
// gives the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/diagnostics.h"
#include "gnss/atmosphere.h"
#include "gnss/rinex_obs.h"
#include "gnss/satellite_state.h"
#include "gnss/spp_range_model.h"
#include "sim/gnss_constellation.h"
#include "sim/gnss_dataset.h"
#include "sim/gnss_error_model.h"
#include "sim/gnss_receiver.h"
#include "sim/scenario.h"

using namespace canyon;
using namespace canyon::sim;
namespace fs = std::filesystem;

namespace {

World shortWorld(const std::string& name, double duration_s, void (*tweak)(Scenario&) = nullptr) {
  Scenario s = scenarioByName(name);
  s.duration_s = duration_s;
  s.trajectory.start_still_s = 0.0;  // moving from the first epoch
  if (tweak) tweak(s);
  return buildWorld(s, 3);
}

struct RoverRun {
  gnss::NavData nav;
  ReceiverOutput out;
  gnss::ObsData read;  ///< out.obs written as RINEX and read back
};

RoverRun runRover(const World& w) {
  RoverRun r;
  std::string text;
  r.nav = roundTripNav(scenarioNav(w), text);
  const GnssSpec& g = w.scenario.gnss;
  r.out = simulateReceiver(w, r.nav, {"rover", true, g.rate_hz, g.clock.bias_s, g.clock.drift_sps});
  std::stringstream ss;
  gnss::writeRinexObs(ss, r.out.obs);
  Diagnostics diag;
  r.read = gnss::readRinexObs(ss, "rover.obs", diag);
  EXPECT_EQ(diag.count(), 0u);
  return r;
}

/// Code expected from geometry, clocks and atmosphere (no multipath, noise or NLOS), and the
/// carrier wavelength.
struct Expected {
  double code_m = 0.0, lambda = 0.0;
};

Expected expectedCode(const World& w, const RoverRun& r, std::size_t k, gnss::SatId sat, const gnss::SignalObs& sig) {
  const double dtr = r.out.clock_bias_s[k];
  const GpsTime t_tag = r.read.epochs[k].time;
  const GpsTime t = t_tag - dtr;
  const Eigen::Vector3d rx = w.antennaEcef(std::max(0.0, (t_tag - w.start) - dtr));
  auto st = gnss::satelliteState(r.nav, sat, t - 0.075);
  for (int it = 0; it < 3; ++it) st = gnss::satelliteState(r.nav, sat, t - gnss::geometricRange(st->pos, rx) / kSpeedOfLight);
  const auto& bs = w.scenario.base_station;
  const AtmosphereTruth atm(w.scenario.gnss, r.nav.gps_iono, w.frame,
                            {std::sin(bs.azimuth_deg * kDeg), std::cos(bs.azimuth_deg * kDeg), 0.0});
  const Geodetic geo = ecefToGeodetic(rx);
  const AzEl azel = azimuthElevation(rx, st->pos);
  const double f = gnss::signalFrequency(sat, sig, st->freq_channel);
  const double iono = atm.ionoL1(t, rx, geo, azel) * std::pow(1575.42e6 / f, 2);
  Expected e;
  e.code_m = gnss::geometricRange(st->pos, rx) + kSpeedOfLight * (dtr - st->clock_s) + iono + atm.tropo(t, rx, geo, azel);
  e.lambda = kSpeedOfLight / f;
  return e;
}

std::map<std::pair<int64_t, gnss::SatId>, SkyRow> skyIndex(const RoverRun& r) {
  std::map<std::pair<int64_t, gnss::SatId>, SkyRow> m;
  for (const SkyRow& row : r.out.sky) m[{row.t_ns, row.sat}] = row;
  return m;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(GnssObs, LosCodeMatchesModelWithinNoise) {
  const World w = shortWorld("open-sky", 4.0, [](Scenario& s) { s.gnss.multipath.enabled = false; });
  const RoverRun r = runRover(w);
  ASSERT_EQ(r.read.epochs.size(), 40u);
  const auto sky = skyIndex(r);
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.read.epochs.size(); ++k)
    for (const auto& so : r.read.epochs[k].sats) {
      if (sky.at({r.read.epochs[k].time.ns, so.sat}).state != SkyState::LOS) continue;
      for (const auto& sig : so.signals) {
        ASSERT_TRUE(std::isfinite(sig.code_m) && std::isfinite(sig.phase_cyc) && std::isfinite(sig.doppler_hz) &&
                    std::isfinite(sig.cn0_dbhz));
        const double sigma = w.scenario.gnss.thermal_noise.code_sigma_m * noiseScale(w.scenario.gnss.thermal_noise, sig.cn0_dbhz);
        const double res = sig.code_m - expectedCode(w, r, k, so.sat, sig).code_m;
        EXPECT_LT(std::abs(res), 5.0 * sigma + 0.002) << so.sat.toString() << sig.code();
        sum2 += res * res / (sigma * sigma);
        ++n;
      }
    }
  ASSERT_GT(n, 3000u);  // about 40 satellites, 2-3 signals, 40 epochs
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(n)), 1.0, 0.1);  // normalised RMS: the noise is as modelled
}

TEST(GnssObs, NlosDelayedBlockedAbsentAndNewArcsFlagged) {
  const World w = shortWorld("urban-canyon", 15.0, [](Scenario& s) {
    s.gnss.multipath.enabled = false;
    s.gnss.thermal_noise.enabled = false;
    s.gnss.cycle_slips.enabled = false;
  });
  const RoverRun r = runRover(w);
  const auto sky = skyIndex(r);
  std::size_t nlos = 0, blocked = 0, los = 0, reacquired = 0;
  for (const SkyRow& row : r.out.sky) {
    if (row.state == SkyState::Blocked && row.el > 0.0) ++blocked;
  }
  for (std::size_t k = 0; k < r.read.epochs.size(); ++k) {
    const auto& e = r.read.epochs[k];
    for (const auto& so : e.sats) {
      const SkyRow& row = sky.at({e.time.ns, so.sat});
      ASSERT_NE(row.state, SkyState::Blocked) << "blocked satellites must not be observed";
      for (const auto& sig : so.signals) {
        const double res = sig.code_m - expectedCode(w, r, k, so.sat, sig).code_m;
        if (row.state == SkyState::NLOS) {
          EXPECT_GT(row.excess_m, 0.0);
          EXPECT_NEAR(res, row.excess_m, 0.002);
          ++nlos;
        } else {
          EXPECT_NEAR(res, 0.0, 0.002);
          ++los;
        }
      }
      // A satellite missing at the previous epoch starts a new arc: every phase is flagged.
      if (k > 0 && !r.read.epochs[k - 1].find(so.sat)) {
        ++reacquired;
        for (const auto& sig : so.signals) EXPECT_EQ(sig.lli & 1, 1) << so.sat.toString() << " at epoch " << k;
      } else if (k > 0) {
        for (const auto& sig : so.signals) {
          if (r.read.epochs[k - 1].find(so.sat)->find(sig.band, sig.attr)) {
            EXPECT_EQ(sig.lli & 1, 0) << "no slips enabled: " << so.sat.toString();
          }
        }
      }
    }
  }
  EXPECT_GT(nlos, 10u);
  EXPECT_GT(los, 100u);
  EXPECT_GT(blocked, 10u);
  EXPECT_GT(reacquired, 0u);
}

TEST(GnssObs, DopplerMatchesPhaseRate) {
  const World w = shortWorld("open-sky", 4.0, [](Scenario& s) {
    s.gnss.multipath.enabled = false;
    s.gnss.thermal_noise.enabled = false;
    s.gnss.cycle_slips.enabled = false;
    s.gnss.clock.phase_noise = 0.0;
    s.gnss.clock.drift_noise = 0.0;
  });
  const RoverRun r = runRover(w);
  const double dt = 1.0 / w.scenario.gnss.rate_hz;
  std::size_t n = 0;
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < r.read.epochs.size(); ++k)
    for (const auto& so : r.read.epochs[k].sats) {
      const auto* prev = r.read.epochs[k - 1].find(so.sat);
      const auto* next = r.read.epochs[k + 1].find(so.sat);
      if (!prev || !next) continue;
      for (const auto& sig : so.signals) {
        const auto* a = prev->find(sig.band, sig.attr);
        const auto* b = next->find(sig.band, sig.attr);
        if (!a || !b) continue;
        const double lambda = expectedCode(w, r, k, so.sat, sig).lambda;
        const double phase_rate = (b->phase_cyc - a->phase_cyc) * lambda / (2.0 * dt);  // m/s
        worst = std::max(worst, std::abs(-sig.doppler_hz * lambda - phase_rate));
        ++n;
      }
    }
  ASSERT_GT(n, 2000u);
  EXPECT_LT(worst, 0.02);  // m/s; the Doppler leaves out the slow change of the atmosphere
}

TEST(GnssObs, SameSeedSameBytesOtherSeedOtherNoise) {
  Scenario s = scenarioByName("open-sky");
  s.duration_s = 3.0;
  s.gnss.base_rate_hz = 1.0;
  const fs::path root = fs::temp_directory_path() / "canyon_sim_gnss_det";
  fs::remove_all(root);
  std::map<std::string, std::string> files[3];
  const uint64_t seeds[3] = {5, 5, 6};
  for (int i = 0; i < 3; ++i) {
    const fs::path dir = root / std::to_string(i);
    const World w = buildWorld(s, seeds[i]);
    const GnssStats st = writeGnss(w, dir.string());
    EXPECT_EQ(st.rover_epochs, 30u);
    EXPECT_EQ(st.base_epochs, 3u);
    for (const char* f : {"rover.obs", "base.obs", "nav.rnx", "sky.csv"}) files[i][f] = slurp(dir / "gnss" / f);
  }
  for (const auto& [name, bytes] : files[0]) {
    EXPECT_FALSE(bytes.empty()) << name;
    EXPECT_TRUE(bytes == files[1].at(name)) << name << " differs for the same seed";
  }
  EXPECT_NE(files[0].at("rover.obs"), files[2].at("rover.obs"));
  EXPECT_NE(files[0].at("base.obs"), files[2].at("base.obs"));
  EXPECT_EQ(files[0].at("nav.rnx"), files[2].at("nav.rnx"));  // orbits belong to the world, not the seed
  EXPECT_EQ(files[0].at("sky.csv").rfind(
                "#timestamp [ns],sat,elevation_deg,azimuth_deg,state,tracked,cn0_dbhz,multipath_m,nlos_excess_m\n", 0),
            0u);
  fs::remove_all(root);
}
