// RTK on the shared real data against known truth and against rnx2rtkp (issue 3's acceptance
// figures, asserted): Septentrio static 1 m baseline and the GEONET 3.3 km pair.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_rtk.h"
#include "solution/readers.h"

using namespace canyon;
namespace fs = std::filesystem;

namespace {

class Collect : public SolutionWriter {
 public:
  void write(const SolutionEpoch& e) override { epochs.push_back(e); }
  std::vector<SolutionEpoch> epochs;
};

std::optional<fs::path> dataDir(const std::string& rel) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root || !fs::exists(*root / rel)) return std::nullopt;
  return *root / rel;
}

Eigen::Vector3d llhFile(const fs::path& p) {
  std::ifstream f(p);
  double lat = 0, lon = 0, h = 0;
  f >> lat >> lon >> h;
  return geodeticToEcef({lat * kDeg, lon * kDeg, h});
}

struct Septentrio {
  pipeline::SolveConfig cfg;
  Eigen::Vector3d rover_truth;
};

std::optional<Septentrio> septentrio() {
  const auto d = dataDir("gnss/matrtklib_static_septentrio_2024");
  if (!d) return std::nullopt;
  Septentrio s;
  s.cfg.mode = "rtk";
  s.cfg.input.rover = (*d / "rover.obs").string();
  s.cfg.input.base = (*d / "base.obs").string();
  s.cfg.input.nav = {(*d / "base.nav").string()};
  const Eigen::Vector3d b = llhFile(*d / "base_position.txt");
  s.cfg.input.base_pos = std::to_string(b.x()) + "," + std::to_string(b.y()) + "," + std::to_string(b.z());
  s.rover_truth = llhFile(*d / "rover_position.txt");
  return s;
}

struct Figures {
  double fix_rate = 0, mean_err = 0, max_err = 0;
};

Figures score(const std::vector<SolutionEpoch>& sol, const Eigen::Vector3d& truth) {
  Figures f;
  int fixed = 0;
  for (const auto& e : sol) {
    if (e.quality != Quality::Fixed) continue;
    const double err = (e.pos - truth).norm();
    ++fixed;
    f.mean_err += err;
    f.max_err = std::max(f.max_err, err);
  }
  f.fix_rate = sol.empty() ? 0.0 : static_cast<double>(fixed) / static_cast<double>(sol.size());
  if (fixed) f.mean_err /= fixed;
  return f;
}

}  // namespace

TEST(RtkRealData, SeptentrioStaticFixesAndStaysWithinACentimetre) {
  auto s = septentrio();
  if (!s) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(s->cfg, diag);
  Collect out;
  pipeline::runRtk(s->cfg, in, out);
  ASSERT_EQ(out.epochs.size(), in.rover.epochs.size());
  const Figures f = score(out.epochs, s->rover_truth);
  EXPECT_GE(f.fix_rate, 0.99);
  EXPECT_LT(f.mean_err, 0.01);
  EXPECT_LT(f.max_err, 0.03);
}

// The C/N0 weighting measures each signal against the LOS C/N0 learned for its system, band and
// elevation. On this open-sky receiver, where every signal is LOS whatever its C/N0 (band medians
// 33-46 dB-Hz), it must leave the solution as good as without it. A fixed 45 dB-Hz reference did
// not: it down-weighted the clean L2W and low signals and took the 3D RMS from 2.5 to 4.3 mm.
TEST(RtkRealData, Cn0WeightingCostsNothingUnderOpenSky) {
  auto s = septentrio();
  if (!s) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(s->cfg, diag);
  ASSERT_TRUE(s->cfg.rtk.stochastic.cn0_weighting);
  Collect on, off;
  pipeline::runRtk(s->cfg, in, on);
  s->cfg.rtk.stochastic.cn0_weighting = false;
  pipeline::runRtk(s->cfg, in, off);
  const Figures f_on = score(on.epochs, s->rover_truth), f_off = score(off.epochs, s->rover_truth);
  EXPECT_GE(f_on.fix_rate, f_off.fix_rate);
  EXPECT_LT(f_on.mean_err, 1.15 * f_off.mean_err) << f_on.mean_err << " against " << f_off.mean_err;
  EXPECT_LT(f_on.max_err, 1.15 * f_off.max_err) << f_on.max_err << " against " << f_off.max_err;
}

// The dense window solver (default) and ceres::Solve minimize the same factors: the same epochs
// fix, at the same positions to well under a millimetre.
TEST(RtkRealData, DenseAndCeresSolversAgree) {
  auto s = septentrio();
  if (!s) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(s->cfg, diag);
  Collect dense, ceres;
  ASSERT_EQ(s->cfg.rtk.solver, "dense");
  pipeline::runRtk(s->cfg, in, dense);
  s->cfg.rtk.solver = "ceres";
  pipeline::runRtk(s->cfg, in, ceres);
  ASSERT_EQ(dense.epochs.size(), ceres.epochs.size());
  int same_quality = 0;
  double max_diff = 0.0;
  for (std::size_t i = 0; i < dense.epochs.size(); ++i) {
    if (dense.epochs[i].quality != ceres.epochs[i].quality) continue;
    ++same_quality;
    max_diff = std::max(max_diff, (dense.epochs[i].pos - ceres.epochs[i].pos).norm());
  }
  EXPECT_GE(same_quality, static_cast<int>(0.99 * static_cast<double>(dense.epochs.size())));
  EXPECT_LT(max_diff, 1e-3);
}

TEST(RtkRealData, UnflaggedCycleSlipStartsANewArcAndTheFixStaysRight) {
  auto s = septentrio();
  if (!s) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  pipeline::GnssInputs in = pipeline::loadGnssInputs(s->cfg, diag);
  in.rover.epochs.resize(std::min<std::size_t>(in.rover.epochs.size(), 150));
  // From epoch 60 on, one GPS satellite's L1 phase jumps by 7 cycles (1.3 m) with no LLI: only
  // the geometry-free / Melbourne-Wubbena / Doppler tests can see it.
  const gnss::SatId victim = in.rover.epochs[60].sats.front().sat;
  for (std::size_t k = 60; k < in.rover.epochs.size(); ++k)
    for (auto& sat : in.rover.epochs[k].sats)
      if (sat.sat == victim)
        for (auto& sig : sat.signals)
          if (sig.band == '1' && std::isfinite(sig.phase_cyc)) sig.phase_cyc += 7.0;
  Collect out;
  pipeline::runRtk(s->cfg, in, out);
  const Figures f = score(out.epochs, s->rover_truth);
  EXPECT_GE(f.fix_rate, 0.95);
  EXPECT_LT(f.max_err, 0.03);
}

TEST(RtkRealData, GeonetFixRateNoLowerThanRnx2rtkpAndAgreesWithItsFixes) {
  const auto d = dataDir("gnss/rtklib_geonet_0759_3040_2005");
  if (!d) GTEST_SKIP() << "skipped: data not found";
  if (std::system("command -v rnx2rtkp >/dev/null 2>&1") != 0) GTEST_SKIP() << "skipped: rnx2rtkp not installed";
  pipeline::SolveConfig cfg;
  cfg.mode = "rtk";
  cfg.input.rover = (*d / "07590920.05o").string();
  cfg.input.base = (*d / "30400920.05o").string();
  cfg.input.nav = {(*d / "30400920.05n").string()};
  Diagnostics diag;
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(cfg, diag);
  Collect out;
  pipeline::runRtk(cfg, in, out);

  const fs::path tmp = fs::temp_directory_path() / ("canyon_geonet_" + std::to_string(::getpid()) + ".pos");
  const Eigen::Vector3d& b = in.base->header.approx_pos;
  std::ostringstream cmd;
  cmd.precision(12);
  cmd << "rnx2rtkp -k " << CANYON_SOURCE_DIR << "/bench/rtklib/rtk.conf -f 2 -r " << b.x() << ' ' << b.y() << ' ' << b.z()
      << " -o " << tmp << ' ' << cfg.input.rover << ' ' << cfg.input.base << ' ' << cfg.input.nav[0] << " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.str().c_str()), 0);
  Diagnostics d2;
  const std::vector<SolutionEpoch> rtklib = readTrajectory(tmp.string(), d2);
  fs::remove(tmp);
  ASSERT_FALSE(rtklib.empty());

  std::size_t r_fixed = 0, c_fixed = 0, both = 0;
  double worst = 0.0;
  for (const auto& r : rtklib) r_fixed += r.quality == Quality::Fixed;
  for (const auto& c : out.epochs) {
    if (c.quality != Quality::Fixed) continue;
    ++c_fixed;
    for (const auto& r : rtklib)
      if (r.quality == Quality::Fixed && std::abs(r.time - c.time) < 1e-3) {
        ++both;
        worst = std::max(worst, (r.pos - c.pos).norm());
      }
  }
  EXPECT_GE(static_cast<double>(c_fixed) / static_cast<double>(out.epochs.size()),
            static_cast<double>(r_fixed) / static_cast<double>(rtklib.size()));
  EXPECT_GE(both, r_fixed * 9 / 10);  // the epochs line up in time (clock-corrected stamps)
  EXPECT_LT(worst, 0.02);
}

TEST(RtkRealData, AntennaDeltaMovesTheWrittenMarkerNotTheAntenna) {
  auto s = septentrio();
  if (!s) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  pipeline::GnssInputs in = pipeline::loadGnssInputs(s->cfg, diag);
  in.rover.epochs.resize(20);
  Collect plain;
  pipeline::runRtk(s->cfg, in, plain);
  // The rover antenna 1.5 m above its marker and 0.2 m east: the solved antenna stays where it
  // is, so the written marker must move by that much down and west.
  in.rover.header.antenna_delta_hen = Eigen::Vector3d(1.5, 0.2, 0.0);
  Collect shifted;
  pipeline::runRtk(s->cfg, in, shifted);
  ASSERT_EQ(plain.epochs.size(), shifted.epochs.size());
  const Geodetic g = ecefToGeodetic(s->rover_truth);
  const Eigen::Matrix3d R = rotEcefToEnu(g.lat, g.lon);
  for (std::size_t k = 0; k < plain.epochs.size(); ++k) {
    const Eigen::Vector3d d = R * (shifted.epochs[k].pos - plain.epochs[k].pos);
    EXPECT_NEAR(d.x(), -0.2, 1e-3);
    EXPECT_NEAR(d.y(), 0.0, 1e-3);
    EXPECT_NEAR(d.z(), -1.5, 1e-3);
  }
  // Same for the base: its antenna delta moves the antenna the DDs are formed from, so a base
  // delta shifts the rover solution by the same vector.
  in.rover.header.antenna_delta_hen.setZero();
  pipeline::GnssInputs in2 = in;
  in2.base->header.antenna_delta_hen = Eigen::Vector3d(0.5, 0.0, 0.0);
  Collect base_shift;
  pipeline::runRtk(s->cfg, in2, base_shift);
  for (std::size_t k = 0; k < plain.epochs.size(); ++k)
    EXPECT_NEAR((R * (base_shift.epochs[k].pos - plain.epochs[k].pos)).z(), 0.5, 1e-3);
}
