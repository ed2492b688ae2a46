// Ephemeris selection rules (ephemeris_selection.cpp) on synthetic records.
#include <gtest/gtest.h>

#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

const GpsTime kT0 = GpsTime::fromWeekTow(2320, 100800.0);

KeplerEphemeris kepler(SatId sat, GpsTime toe, int iode, int health = 0, int code = 0) {
  KeplerEphemeris e;
  e.sat = sat;
  e.toe = e.toc = toe;
  e.toe_s = toe.tow();
  e.week = toe.week();
  e.sqrt_a = 5153.6;
  e.e = 0.01;
  e.i0 = 0.96;
  e.iode = iode;
  e.health = health;
  e.code = code;
  e.accuracy_m = 2.0;
  return e;
}

GlonassEphemeris glonass(int slot, GpsTime toe, int health = 0) {
  GlonassEphemeris g;
  g.sat = {System::GLO, static_cast<uint8_t>(slot)};
  g.toe = toe;
  g.pos = {1.5e7, -1.0e7, 1.6e7};
  g.vel = {1000.0, 2000.0, -500.0};
  g.health = health;
  g.freq_channel = -4;
  return g;
}

const SatId kG1{System::GPS, 1};

TEST(EphemerisSelection, NearestToeAndTieGoesToThePast) {
  NavData nav;
  for (int k = 0; k < 3; ++k) nav.kepler.push_back(kepler(kG1, kT0 + 7200.0 * k, k));
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 3599.0)->iode, 0);
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 3600.0)->iode, 0);  // tie: toe <= t wins
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 3601.0)->iode, 1);
  // Order in the vector does not matter.
  std::swap(nav.kepler[0], nav.kepler[1]);
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 3600.0)->iode, 0);
}

TEST(EphemerisSelection, GpsWindowIsTwoHoursOrHalfTheFitInterval) {
  NavData nav;
  nav.kepler.push_back(kepler(kG1, kT0, 1));
  EXPECT_NE(selectKepler(nav, kG1, kT0 + 7200.0), nullptr);
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 7201.0), nullptr);
  EXPECT_EQ(selectKepler(nav, kG1, kT0 - 7201.0), nullptr);
  nav.kepler[0].fit_interval_h = 6.0;
  EXPECT_NE(selectKepler(nav, kG1, kT0 + 10800.0), nullptr);
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 10801.0), nullptr);
}

TEST(EphemerisSelection, WindowsPerSystem) {
  NavData nav;
  const SatId e1{System::GAL, 1}, c1{System::BDS, 11}, j1{System::QZS, 1};
  nav.kepler.push_back(kepler(e1, kT0, 1));
  nav.kepler.push_back(kepler(c1, kT0, 1));
  nav.kepler.push_back(kepler(j1, kT0, 1));
  nav.glonass.push_back(glonass(3, kT0));
  EXPECT_NE(selectKepler(nav, e1, kT0 + 14400.0), nullptr);
  EXPECT_EQ(selectKepler(nav, e1, kT0 + 14401.0), nullptr);
  EXPECT_NE(selectKepler(nav, c1, kT0 - 3600.0), nullptr);
  EXPECT_EQ(selectKepler(nav, c1, kT0 - 3601.0), nullptr);
  EXPECT_NE(selectKepler(nav, j1, kT0 + 7200.0), nullptr);
  EXPECT_EQ(selectKepler(nav, j1, kT0 + 7201.0), nullptr);
  const SatId r3{System::GLO, 3};
  EXPECT_NE(selectGlonass(nav, r3, kT0 + 1800.0), nullptr);
  EXPECT_EQ(selectGlonass(nav, r3, kT0 + 1801.0), nullptr);
  EXPECT_EQ(selectGlonass(nav, {System::GLO, 4}, kT0), nullptr);
}

TEST(EphemerisSelection, Health) {
  NavData nav;
  nav.kepler.push_back(kepler(kG1, kT0, 1, /*health=*/0));
  nav.kepler.push_back(kepler(kG1, kT0 + 7200.0, 2, /*health=*/1));
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 7000.0)->iode, 1);  // the nearer one is unhealthy
  EXPECT_EQ(selectKepler(nav, kG1, kT0 + 7000.0, true)->iode, 2);
  EXPECT_FALSE(satelliteState(nav, kG1, kT0 + 9000.0).has_value());
  EXPECT_TRUE(satelliteState(nav, kG1, kT0 + 9000.0, true).has_value());
  // QZSS: bit 0 (L6 health) does not make the L1 record unusable; other bits do.
  const SatId j2{System::QZS, 2};
  nav.kepler.push_back(kepler(j2, kT0, 7, 1));
  EXPECT_NE(selectKepler(nav, j2, kT0), nullptr);
  nav.kepler.back().health = 2;
  EXPECT_EQ(selectKepler(nav, j2, kT0), nullptr);
  // GLONASS
  nav.glonass.push_back(glonass(5, kT0, 1));
  EXPECT_EQ(selectGlonass(nav, {System::GLO, 5}, kT0), nullptr);
  EXPECT_NE(selectGlonass(nav, {System::GLO, 5}, kT0, true), nullptr);
}

TEST(EphemerisSelection, GalileoMessageKind) {
  const SatId e5{System::GAL, 5};
  NavData nav;
  nav.kepler.push_back(kepler(e5, kT0, 1, 0, 517));          // I/NAV
  nav.kepler.push_back(kepler(e5, kT0 + 600.0, 2, 0, 258));  // F/NAV, nearer below
  const GpsTime t = kT0 + 600.0;
  EXPECT_EQ(selectKepler(nav, e5, t)->iode, 1);  // preferred kind beats a nearer toe
  EXPECT_EQ(selectKepler(nav, e5, t, false, GalileoNav::PreferFnav)->iode, 2);
  // Only the other kind within the window: it is used.
  nav.kepler[0].toe = kT0 - 6 * 3600.0;
  EXPECT_EQ(selectKepler(nav, e5, t)->iode, 2);
}

TEST(EphemerisSelection, SatelliteStateDispatch) {
  NavData nav;
  nav.kepler.push_back(kepler(kG1, kT0, 1));
  nav.glonass.push_back(glonass(9, kT0));
  const auto k = satelliteState(nav, kG1, kT0 + 100.0);
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->pos, keplerState(nav.kepler[0], kT0 + 100.0).pos);
  EXPECT_DOUBLE_EQ(k->variance_m2, 4.0);
  const auto g = satelliteState(nav, {System::GLO, 9}, kT0 + 100.0);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->freq_channel, -4);
  EXPECT_FALSE(satelliteState(nav, {System::SBS, 20}, kT0).has_value());
  EXPECT_FALSE(satelliteState(nav, {System::IRN, 2}, kT0).has_value());
  EXPECT_FALSE(satelliteState(nav, {System::GPS, 2}, kT0).has_value());
  EXPECT_EQ(glonassChannel(nav, 9), -4);
  EXPECT_FALSE(glonassChannel(nav, 10).has_value());
}

TEST(NavDataMerge, MergeSortAndDedup) {
  NavData a, b;
  a.kepler.push_back(kepler(kG1, kT0 + 7200.0, 2));
  a.kepler.push_back(kepler(kG1, kT0, 1));
  b.kepler.push_back(kepler(kG1, kT0, 1));  // exact duplicate
  b.kepler.push_back(kepler({System::GAL, 3}, kT0, 1, 0, 517));
  b.kepler.push_back(kepler({System::GAL, 3}, kT0, 1, 0, 258));  // same toe, other message
  b.glonass.push_back(glonass(2, kT0));
  b.glonass.push_back(glonass(2, kT0));
  b.gps_iono.valid = true;
  b.gps_iono.alpha[0] = 1e-8;
  b.leap_seconds = 18;
  b.skipped_records = 3;
  a.merge(b);
  EXPECT_EQ(a.kepler.size(), 5u);
  EXPECT_TRUE(a.gps_iono.valid);
  EXPECT_EQ(a.leap_seconds, 18);
  EXPECT_EQ(a.skipped_records, 3u);
  a.sortAndDedup();
  ASSERT_EQ(a.kepler.size(), 4u);
  ASSERT_EQ(a.glonass.size(), 1u);
  EXPECT_EQ(a.kepler[0].sat, kG1);
  EXPECT_EQ(a.kepler[0].iode, 1);  // sorted by satellite, then toe
  EXPECT_EQ(a.kepler[1].iode, 2);
  EXPECT_EQ(a.kepler[2].sat.sys, System::GAL);
}

}  // namespace
}  // namespace canyon::gnss
