// GLONASS: integrating one broadcast state vector forward (and backward) by 30 min must land on
// the next (previous) broadcast state vector; 60 s RK4 steps must agree with 10 s steps; velocity
// must be the derivative of position; clock as -tau_n + gamma_n (t - toe).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "common/data_paths.h"
#include "gnss/rinex_nav.h"
#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

std::optional<NavData> septentrioNav() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  const char* rel = "gnss/matrtklib_static_septentrio_2024/base.nav";
  if (!root || !std::filesystem::exists(*root / rel)) return std::nullopt;
  Diagnostics diag;
  return readRinexNav((*root / rel).string(), diag);
}

/// Consecutive records (toe 30 min apart) of the same slot.
std::vector<std::pair<const GlonassEphemeris*, const GlonassEphemeris*>> pairs(const NavData& nav) {
  std::map<SatId, std::vector<const GlonassEphemeris*>> by;
  for (const auto& g : nav.glonass) by[g.sat].push_back(&g);
  std::vector<std::pair<const GlonassEphemeris*, const GlonassEphemeris*>> out;
  for (auto& [sat, v] : by) {
    std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->toe < b->toe; });
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i]->toe - v[i - 1]->toe == 1800.0) out.push_back({v[i - 1], v[i]});
  }
  return out;
}

TEST(GlonassOrbit, IntegrationReachesTheNextBroadcastState) {
  const auto nav = septentrioNav();
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  const auto ps = pairs(*nav);
  ASSERT_GE(ps.size(), 8u);
  double worst_fwd = 0, worst_bwd = 0, worst_vel = 0, worst_clk = 0, worst_mid = 0;
  for (const auto& [a, b] : ps) {
    SCOPED_TRACE(a->sat.toString());
    const SatState f = glonassState(*a, b->toe), r = glonassState(*b, a->toe);
    const SatState ma = glonassState(*a, a->toe + 900.0), mb = glonassState(*b, a->toe + 900.0);
    worst_fwd = std::max(worst_fwd, (f.pos - b->pos).norm());
    worst_bwd = std::max(worst_bwd, (r.pos - a->pos).norm());
    worst_vel = std::max(worst_vel, (f.vel - b->vel).norm());
    worst_clk = std::max(worst_clk, std::fabs(f.clock_s - (-b->tau_n)) * 1e9);
    worst_mid = std::max(worst_mid, (ma.pos - mb.pos).norm());
    EXPECT_LT((f.pos - b->pos).norm(), 10.0);
    EXPECT_LT((r.pos - a->pos).norm(), 10.0);
    EXPECT_LT((f.vel - b->vel).norm(), 0.01);
    EXPECT_LT(std::fabs(f.clock_s + b->tau_n), 5e-9);
    EXPECT_LT((ma.pos - mb.pos).norm(), 5.0);  // continuity at the switch time
    EXPECT_NEAR(f.pos.norm(), 25510e3, 100e3);  // GLONASS a = 25510 km, e ~ 0
  }
  RecordProperty("forward_m", std::to_string(worst_fwd));
  RecordProperty("backward_m", std::to_string(worst_bwd));
  RecordProperty("velocity_mps", std::to_string(worst_vel));
  RecordProperty("clock_ns", std::to_string(worst_clk));
  RecordProperty("switch_m", std::to_string(worst_mid));
}

TEST(GlonassOrbit, StepSizeAndVelocity) {
  const auto nav = septentrioNav();
  if (!nav) GTEST_SKIP() << "skipped: data not found";
  ASSERT_FALSE(nav->glonass.empty());
  for (const auto& g : nav->glonass) {
    // Reference: 90 chained 10 s integrations (each a single RK4 step of 10 s).
    GlonassEphemeris e = g;
    for (int i = 0; i < 90; ++i) {
      const SatState s = glonassState(e, e.toe + 10.0);
      e.pos = s.pos;
      e.vel = s.vel;
      e.toe = e.toe + 10.0;
    }
    const SatState coarse = glonassState(g, g.toe + 900.0);
    EXPECT_LT((coarse.pos - e.pos).norm(), 0.01) << g.sat.toString();
    // Velocity against the central difference of position.
    const double h = 0.5;
    const SatState p = glonassState(g, g.toe + 600.0 + h), m = glonassState(g, g.toe + 600.0 - h);
    const SatState c = glonassState(g, g.toe + 600.0);
    EXPECT_LT((c.vel - (p.pos - m.pos) / (2 * h)).norm(), 0.01) << g.sat.toString();
  }
}

TEST(GlonassOrbit, ClockAndIdentity) {
  GlonassEphemeris g;
  g.sat = {System::GLO, 7};
  g.toe = GpsTime::fromUtc({2024, 6, 24, 8, 15, 0.0});
  g.pos = {1.5e7, -1.0e7, 1.6e7};
  g.vel = {1000.0, 2000.0, -500.0};
  g.tau_n = 8.9e-5;
  g.gamma_n = 9.1e-13;
  g.freq_channel = -3;
  const SatState at = glonassState(g, g.toe);
  EXPECT_EQ(at.pos, g.pos);  // no step at toe
  EXPECT_EQ(at.vel, g.vel);
  EXPECT_DOUBLE_EQ(at.clock_s, -8.9e-5);
  const SatState later = glonassState(g, g.toe + 600.0);
  EXPECT_DOUBLE_EQ(later.clock_s, -8.9e-5 + 9.1e-13 * 600.0);
  EXPECT_DOUBLE_EQ(later.clock_drift, 9.1e-13);
  EXPECT_EQ(later.freq_channel, -3);
  EXPECT_GT(later.variance_m2, 0.0);
}

}  // namespace
}  // namespace canyon::gnss
