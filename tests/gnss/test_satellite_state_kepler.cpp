// Kepler orbits (GPS, Galileo, BeiDou MEO/IGSO/GEO, QZSS) checked without reference orbits:
//  - a hand-built circular equatorial orbit against the closed form;
//  - orbit radius within A(1 -+ e) of real ephemerides;
//  - continuity: two consecutive broadcast sets of one satellite agree at the switch time (the
//    midpoint between their toe) in position and clock;
//  - velocity and clock drift equal the central difference of position and clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>

#include "common/data_paths.h"
#include "common/geodesy.h"
#include "gnss/rinex_nav.h"
#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

std::optional<NavData> loadNav(const char* rel) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root || !std::filesystem::exists(*root / rel)) return std::nullopt;
  Diagnostics diag;
  return readRinexNav((*root / rel).string(), diag);
}

constexpr const char* kGeonet = "gnss/rtklib_geonet_0759_3040_2005/07590920.05n";
constexpr const char* kHkBds = "gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19b";
constexpr const char* kSept = "gnss/matrtklib_static_septentrio_2024/base.nav";

// Disagreements at the switch time over all pairs: the 90th percentile and the largest.
// Measured with this code (pairs at the nominal spacing, healthy, same message kind):
//   GEONET 2005 GPS      p90 0.81 m 0.62 ns, max 6.7 m 13.2 ns (upload boundaries, Block IIA clocks)
//   HKSC 2019 GPS        p90 0.77 m 0.64 ns, max 3.6 m  2.0 ns
//   HKSC 2019 BDS MEO/IGSO p90 0.47 m 1.30 ns, max 7.8 m 14.8 ns (BDS-2 clocks)
//   HKSC 2019 BDS GEO    p90 1.11 m 0.74 ns, max 9.7 m  1.9 ns
//   Septentrio 2024 GAL  p90 0.25 m 0.16 ns, max 0.26 m 0.18 ns
// A wrong model term (time scale, rotation, node, GEO rotation) shows as tens of metres or more.
struct Jumps {
  std::vector<double> pos_m, clock_ns;
  double p90Pos() const { return quantile(pos_m, 0.9); }
  double p90Clock() const { return quantile(clock_ns, 0.9); }
  double maxPos() const { return quantile(pos_m, 1.0); }
  double maxClock() const { return quantile(clock_ns, 1.0); }
  std::size_t pairs() const { return pos_m.size(); }
  static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  }
};

/// Largest disagreement of consecutive sets (toe 10 min .. max_gap apart, same message kind).
Jumps continuity(const NavData& nav, const std::function<bool(const KeplerEphemeris&)>& use, double max_gap_s) {
  std::map<std::pair<SatId, int>, std::vector<const KeplerEphemeris*>> by_sat;
  for (const auto& e : nav.kepler)
    if (use(e) && e.health == 0) by_sat[{e.sat, e.code}].push_back(&e);
  Jumps j;
  for (auto& [key, v] : by_sat) {
    std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->toe < b->toe; });
    for (std::size_t i = 1; i < v.size(); ++i) {
      const double gap = v[i]->toe - v[i - 1]->toe;
      if (gap < 600.0 || gap > max_gap_s) continue;  // skip re-uploads with the same toe
      const GpsTime mid = v[i - 1]->toe + gap / 2;
      const SatState a = keplerState(*v[i - 1], mid), b = keplerState(*v[i], mid);
      j.pos_m.push_back((a.pos - b.pos).norm());
      j.clock_ns.push_back(std::fabs(a.clock_s - b.clock_s) * 1e9);
    }
  }
  return j;
}

/// Velocity and clock drift against central differences at toe - 1 h, toe, toe + 1 h.
void expectDerivatives(const KeplerEphemeris& e) {
  for (double dt : {-3600.0, 0.0, 3600.0}) {
    const GpsTime t = e.toe + dt;
    const double h = 0.5;
    const SatState s = keplerState(e, t), sp = keplerState(e, t + h), sm = keplerState(e, t - h);
    const Eigen::Vector3d v_num = (sp.pos - sm.pos) / (2 * h);
    EXPECT_LT((s.vel - v_num).norm(), 1e-3) << e.sat.toString() << " dt " << dt;
    EXPECT_NEAR(s.clock_drift, (sp.clock_s - sm.clock_s) / (2 * h), 1e-15) << e.sat.toString();
  }
}

bool isSys(const KeplerEphemeris& e, System s) { return e.sat.sys == s; }

TEST(KeplerOrbit, CircularEquatorialClosedForm) {
  // e = 0, i = 0, no harmonics: r = A, ECEF longitude = Omega0 + omega + M0 + n tk - we (toe + tk).
  KeplerEphemeris e;
  e.sat = {System::GPS, 1};
  e.sqrt_a = 5153.7;
  e.omega0 = 0.3;
  e.omega = 0.2;
  e.m0 = 0.1;
  e.toe = GpsTime::fromWeekTow(2000, 86400.0);
  e.toe_s = 86400.0;
  e.toc = e.toe;
  e.af0 = 1e-4;
  e.af1 = 1e-11;
  const double a = e.sqrt_a * e.sqrt_a, n = std::sqrt(3.986005e14 / (a * a * a));
  for (double tk : {-3600.0, 0.0, 1234.5}) {
    const SatState s = keplerState(e, e.toe + tk);
    const double lon = 0.3 + 0.2 + 0.1 + n * tk - kOmegaEarth * (86400.0 + tk);
    EXPECT_NEAR(s.pos.x(), a * std::cos(lon), 1e-4);
    EXPECT_NEAR(s.pos.y(), a * std::sin(lon), 1e-4);
    EXPECT_NEAR(s.pos.z(), 0.0, 1e-6);
    EXPECT_NEAR(s.clock_s, 1e-4 + 1e-11 * tk, 1e-18);  // no relativity for e = 0
    EXPECT_NEAR(s.vel.norm(), a * (n - kOmegaEarth), 1e-6);
  }
}

TEST(KeplerOrbit, RelativisticClockTerm) {
  // dtr = -2 sqrt(mu) e sqrt(A) sin(E) / c^2: largest at E = 90 deg (M = 90 deg - e rad).
  KeplerEphemeris e;
  e.sat = {System::GPS, 1};
  e.sqrt_a = 5153.7;
  e.e = 0.01;
  e.m0 = kPi / 2 - 0.01;
  e.toe = e.toc = GpsTime::fromWeekTow(2000, 0.0);
  const SatState s = keplerState(e, e.toe);
  EXPECT_NEAR(s.clock_s, -4.442807633e-10 * 0.01 * 5153.7, 1e-15);  // F of IS-GPS-200
}

TEST(KeplerOrbit, GpsRadiusContinuityAndVelocity2005) {
  const auto nav = loadNav(kGeonet);
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  ASSERT_GT(nav->kepler.size(), 100u);
  for (const auto& e : nav->kepler) {
    const double a = e.sqrt_a * e.sqrt_a;
    for (double dt : {-7200.0, 0.0, 7200.0}) {
      const double r = keplerState(e, e.toe + dt).pos.norm();
      EXPECT_GT(r, a * (1 - e.e) - 1e3);
      EXPECT_LT(r, a * (1 + e.e) + 1e3);
      EXPECT_NEAR(r, 26560e3, 600e3);
    }
  }
  const Jumps j = continuity(*nav, [](const auto& e) { return isSys(e, System::GPS); }, 2 * 3600.0);
  RecordProperty("gps_p90_jump_m", std::to_string(j.p90Pos()));
  RecordProperty("gps_max_jump_m", std::to_string(j.maxPos()));
  RecordProperty("gps_max_clock_jump_ns", std::to_string(j.maxClock()));
  EXPECT_GT(j.pairs(), 50u);
  EXPECT_LT(j.p90Pos(), 2.0);
  EXPECT_LT(j.p90Clock(), 3.0);
  EXPECT_LT(j.maxPos(), 10.0);
  EXPECT_LT(j.maxClock(), 20.0);
  for (std::size_t i = 0; i < nav->kepler.size(); i += 10) expectDerivatives(nav->kepler[i]);
}

TEST(KeplerOrbit, GpsContinuity2019) {
  const auto nav = loadNav("gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19n");
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  const Jumps j = continuity(*nav, [](const auto& e) { return isSys(e, System::GPS); }, 2 * 3600.0);
  RecordProperty("gps2019_p90_jump_m", std::to_string(j.p90Pos()));
  RecordProperty("gps2019_max_jump_m", std::to_string(j.maxPos()));
  RecordProperty("gps2019_max_clock_jump_ns", std::to_string(j.maxClock()));
  EXPECT_GT(j.pairs(), 50u);
  EXPECT_LT(j.p90Pos(), 2.0);
  EXPECT_LT(j.p90Clock(), 3.0);
  EXPECT_LT(j.maxPos(), 5.0);
  EXPECT_LT(j.maxClock(), 3.0);
}

TEST(KeplerOrbit, GalileoContinuityAndVelocity) {
  const auto nav = loadNav(kSept);
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  const Jumps j = continuity(*nav, [](const auto& e) { return isSys(e, System::GAL); }, 3600.0);
  RecordProperty("gal_p90_jump_m", std::to_string(j.p90Pos()));
  RecordProperty("gal_max_jump_m", std::to_string(j.maxPos()));
  RecordProperty("gal_max_clock_jump_ns", std::to_string(j.maxClock()));
  EXPECT_GT(j.pairs(), 10u);
  EXPECT_LT(j.p90Pos(), 2.0);
  EXPECT_LT(j.p90Clock(), 3.0);
  EXPECT_LT(j.maxPos(), 2.0);
  EXPECT_LT(j.maxClock(), 3.0);
  for (const auto& e : nav->kepler)
    if (e.sat.sys == System::GAL) {
      const double a = e.sqrt_a * e.sqrt_a, r = keplerState(e, e.toe).pos.norm();
      EXPECT_GT(r, a * (1 - e.e) - 1e3);
      EXPECT_LT(r, a * (1 + e.e) + 1e3);
      expectDerivatives(e);
    }
}

TEST(KeplerOrbit, BeidouMeoIgsoContinuity) {
  const auto nav = loadNav(kHkBds);
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  const Jumps j = continuity(*nav, [](const auto& e) { return isSys(e, System::BDS) && !isBdsGeo(e.sat); },
                             3600.0);
  RecordProperty("bds_p90_jump_m", std::to_string(j.p90Pos()));
  RecordProperty("bds_max_jump_m", std::to_string(j.maxPos()));
  RecordProperty("bds_max_clock_jump_ns", std::to_string(j.maxClock()));
  EXPECT_GT(j.pairs(), 50u);
  EXPECT_LT(j.p90Pos(), 2.0);
  EXPECT_LT(j.p90Clock(), 3.0);
  EXPECT_LT(j.maxPos(), 10.0);
  EXPECT_LT(j.maxClock(), 20.0);
  for (const auto& e : nav->kepler) expectDerivatives(e);
}

TEST(KeplerOrbit, BeidouGeoContinuityRadiusAndVelocity) {
  const auto nav = loadNav(kHkBds);
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  const Jumps j = continuity(*nav, [](const auto& e) { return isBdsGeo(e.sat); }, 3600.0);
  RecordProperty("geo_p90_jump_m", std::to_string(j.p90Pos()));
  RecordProperty("geo_max_jump_m", std::to_string(j.maxPos()));
  RecordProperty("geo_max_clock_jump_ns", std::to_string(j.maxClock()));
  EXPECT_GT(j.pairs(), 20u);
  EXPECT_LT(j.p90Pos(), 2.0);
  EXPECT_LT(j.p90Clock(), 3.0);
  EXPECT_LT(j.maxPos(), 15.0);
  EXPECT_LT(j.maxClock(), 5.0);
  for (const auto& e : nav->kepler) {
    if (!isBdsGeo(e.sat)) continue;
    const SatState s = keplerState(e, e.toe + 600.0);
    // Geostationary: radius ~42164 km, latitude near 0, nearly at rest in ECEF (the north-south
    // swing of an orbit inclined by ~1.5 deg is ~80 m/s).
    EXPECT_NEAR(s.pos.norm(), 42164e3, 50e3);
    EXPECT_LT(std::fabs(s.pos.z()) / s.pos.norm(), 0.05);
    EXPECT_LT(s.vel.norm(), 200.0);
    // Hong Kong sees the GEOs between 58.75 and 160 deg East.
    const double lon = std::atan2(s.pos.y(), s.pos.x()) / kDeg;
    EXPECT_GT(lon, 55.0);
    EXPECT_LT(lon, 165.0);
  }
}

TEST(KeplerOrbit, QzssRadiusAndVelocity) {
  const auto nav = loadNav(kSept);
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  int n = 0;
  for (const auto& e : nav->kepler) {
    if (e.sat.sys != System::QZS) continue;
    ++n;
    const double a = e.sqrt_a * e.sqrt_a;
    const double r = keplerState(e, e.toe).pos.norm();
    EXPECT_GT(r, a * (1 - e.e) - 1e3);
    EXPECT_LT(r, a * (1 + e.e) + 1e3);
    expectDerivatives(e);
  }
  EXPECT_EQ(n, 3);
  // The data set has one set per QZSS satellite, so no continuity check is possible here.
}

}  // namespace
}  // namespace canyon::gnss
