// SPP on the real shared data sets: static receivers against their known coordinates, and the
// Hong Kong urban-canyon drive against its ground truth. Skipped when the data are absent.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "gnss/rinex_nav.h"
#include "gnss/rinex_obs.h"
#include "gnss/spp.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {

std::optional<std::filesystem::path> gnssDir(const char* set) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  const auto dir = *root / "gnss" / set;
  if (!std::filesystem::exists(dir)) return std::nullopt;
  return dir;
}

NavData readNavs(const std::vector<std::filesystem::path>& files) {
  Diagnostics diag;
  NavData nav;
  for (const auto& f : files) nav.merge(readRinexNav(f.string(), diag));
  nav.sortAndDedup();
  return nav;
}

struct StaticStats {
  int epochs = 0, solved = 0, with_velocity = 0;
  double rms3d = 0, rms_h = 0, max_speed = 0;
};

StaticStats runStatic(const ObsData& obs, const NavData& nav, const Eigen::Vector3d& truth,
                      const SppOptions& opt) {
  StaticStats s;
  SppSequence seq(opt);
  double sum3 = 0, sumh = 0;
  for (const auto& ep : obs.epochs) {
    ++s.epochs;
    const SppSolution sol = seq.solve(ep, nav);
    if (!sol.valid) continue;
    ++s.solved;
    const Eigen::Vector3d d = ecefToEnu(sol.pos, truth);
    sum3 += d.squaredNorm();
    sumh += d.head<2>().squaredNorm();
    if (sol.has_velocity) {
      ++s.with_velocity;
      s.max_speed = std::max(s.max_speed, sol.vel.norm());
    }
  }
  if (s.solved > 0) {
    s.rms3d = std::sqrt(sum3 / s.solved);
    s.rms_h = std::sqrt(sumh / s.solved);
  }
  return s;
}

}  // namespace

TEST(SppReal, SeptentrioStaticMultiConstellation) {
  const auto dir = gnssDir("matrtklib_static_septentrio_2024");
  if (!dir) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const ObsData obs = readRinexObs((*dir / "rover.obs").string(), diag);
  const NavData nav = readNavs({*dir / "base.nav"});
  double lat = 0, lon = 0, h = 0;
  std::ifstream tf(*dir / "rover_position.txt");
  ASSERT_TRUE(tf >> lat >> lon >> h);
  const Eigen::Vector3d truth = geodeticToEcef({lat * kDeg, lon * kDeg, h});
  const StaticStats all = runStatic(obs, nav, truth, SppOptions{});
  EXPECT_EQ(all.solved, all.epochs);
  EXPECT_LT(all.rms3d, 5.0);  // measured 3.5 m: a ~3 m north bias shared with RTKLIB (ionosphere)
  EXPECT_LT(all.rms_h, 3.5);
  EXPECT_EQ(all.with_velocity, all.solved);
  EXPECT_LT(all.max_speed, 0.2);  // static receiver
  // Each constellation alone (QZSS has too few satellites on its own).
  for (System sys : {System::GPS, System::GAL, System::BDS, System::GLO}) {
    SppOptions o;
    o.systems_mask = 1u << systemIndex(sys);
    const StaticStats one = runStatic(obs, nav, truth, o);
    EXPECT_EQ(one.solved, one.epochs) << systemChar(sys);
    EXPECT_LT(one.rms3d, 5.0) << systemChar(sys);
  }
}

TEST(SppReal, GeonetGpsOnlyAgainstHeaderPosition) {
  const auto dir = gnssDir("rtklib_geonet_0759_3040_2005");
  if (!dir) GTEST_SKIP() << "skipped: data not found";
  for (const char* st : {"0759", "3040"}) {
    Diagnostics diag;
    const std::string base = std::string(st) + "0920.05";
    const ObsData obs = readRinexObs((*dir / (base + "o")).string(), diag);
    const NavData nav = readNavs({*dir / (base + "n")});
    ASSERT_GT(obs.header.approx_pos.norm(), 6e6);
    const StaticStats s = runStatic(obs, nav, obs.header.approx_pos, SppOptions{});
    EXPECT_EQ(s.solved, s.epochs) << st;
    EXPECT_LT(s.rms3d, 3.0) << st;  // measured 1.6 m (0759); no C/N0 in these files
    EXPECT_EQ(s.with_velocity, 0) << st;  // no Doppler observed
  }
}

TEST(SppReal, HongKongUrbanCanyonAgainstGroundTruth) {
  const auto dir = gnssDir("urbannav_hk_tst_20190428_rover_only");
  if (!dir) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const ObsData obs = readRinexObs((*dir / "COM3_190428_124409.obs").string(), diag);
  const NavData nav = readNavs({*dir / "hksc1180.19n", *dir / "hksc1180.19b"});
  std::map<long, Eigen::Vector3d> truth;
  std::ifstream tf(*dir / "groundTruth_TST.csv");
  std::string line;
  while (std::getline(tf, line)) {
    double w = 0, t = 0, la = 0, lo = 0, hh = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &w, &t, &la, &lo, &hh) == 5)
      truth[std::lround(t)] = geodeticToEcef({la * kDeg, lo * kDeg, hh});
  }
  ASSERT_GT(truth.size(), 400u);
  SppOptions opt;
  opt.systems_mask = (1u << systemIndex(System::GPS)) | (1u << systemIndex(System::BDS));
  SppSequence seq(opt);
  std::vector<double> err;
  int constrained = 0;
  for (const auto& ep : obs.epochs) {
    const SppSolution sol = seq.solve(ep, nav);
    const auto it = truth.find(std::lround(ep.time.tow()));
    if (!sol.valid || it == truth.end()) continue;
    err.push_back(ecefToEnu(sol.pos, it->second).head<2>().norm());
    constrained += sol.clock_constraints > 0;
  }
  // The GPS-BDS receiver clock offset is tracked from the first epochs on.
  EXPECT_GT(constrained, 400);
  const ClockPrior isb = seq.clockPrior();
  EXPECT_TRUE(isb.valid[static_cast<size_t>(systemIndex(System::BDS))]);
  EXPECT_LT(std::abs(isb.offset_m[static_cast<size_t>(systemIndex(System::BDS))]), 50.0);
  // rnx2rtkp -p 0 -m 10 -sys G,C gives 211 of these epochs, horizontal RMS 12.9 m, 95 % 28.1 m;
  // this solver measured 485 epochs, 10.5 m and 17.9 m.
  ASSERT_GE(err.size(), 480u);
  double s2 = 0;
  for (double e : err) s2 += e * e;
  std::sort(err.begin(), err.end());
  EXPECT_LT(std::sqrt(s2 / static_cast<double>(err.size())), 12.0);
  EXPECT_LT(err[static_cast<size_t>(0.95 * static_cast<double>(err.size() - 1))], 24.0);
}
