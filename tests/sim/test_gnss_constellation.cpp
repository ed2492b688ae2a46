// Nominal constellations: sizes, visibility, continuity where the ephemeris selection switches
// records, and the deterministic navigation file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/geodesy.h"
#include "gnss/rinex_nav.h"
#include "gnss/satellite_state.h"
#include "sim/gnss_constellation.h"
#include "sim/gnss_dataset.h"

using namespace canyon;
using namespace canyon::sim;
using gnss::System;

namespace {

const std::vector<std::string> kAll = {"G", "R", "E", "C", "J"};
const GpsTime kStart = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0});

std::set<gnss::SatId> satellites(const gnss::NavData& nav, System s) {
  std::set<gnss::SatId> out;
  for (const auto& e : nav.kepler)
    if (e.sat.sys == s) out.insert(e.sat);
  for (const auto& e : nav.glonass)
    if (e.sat.sys == s) out.insert(e.sat);
  return out;
}

}  // namespace

TEST(GnssConstellation, SizesAndCoverage) {
  std::string text;
  const gnss::NavData nav = roundTripNav(nominalConstellations(kAll, kStart, 7200.0), text);
  EXPECT_EQ(satellites(nav, System::GPS).size(), 30u);
  EXPECT_EQ(satellites(nav, System::GAL).size(), 24u);
  EXPECT_EQ(satellites(nav, System::GLO).size(), 24u);
  EXPECT_EQ(satellites(nav, System::BDS).size(), 34u);
  EXPECT_EQ(satellites(nav, System::QZS).size(), 4u);
  // Every satellite has an ephemeris over the whole span, and orbits have the right radius.
  for (System s : {System::GPS, System::GAL, System::GLO, System::BDS, System::QZS})
    for (const auto& sat : satellites(nav, s))
      for (double t = 0.0; t <= 7200.0; t += 600.0) {
        const auto st = gnss::satelliteState(nav, sat, kStart + t);
        ASSERT_TRUE(st.has_value()) << sat.toString() << " at " << t;
        const double r = st->pos.norm();
        EXPECT_GT(r, 25.0e6) << sat.toString();
        EXPECT_LT(r, 46.0e6) << sat.toString();
      }
}

TEST(GnssConstellation, ContinuousAcrossRecordSwitches) {
  std::string text;
  const gnss::NavData nav = roundTripNav(nominalConstellations(kAll, kStart, 7200.0), text);
  // Just before and after every half-hour mark the selection may change record: position
  // differences must match velocity x 2 ms to far better than a millimetre.
  double worst = 0.0;
  for (System s : {System::GPS, System::GAL, System::GLO, System::BDS, System::QZS})
    for (const auto& sat : satellites(nav, s))
      for (int k = 0; k <= 5; ++k) {
        // GPS and Galileo switch on whole hours or half hours, BeiDou 14 s (BDT) and GLONASS
        // 18 s (UTC) later.
        const double shift = s == System::BDS ? 14.0 : s == System::GLO ? 18.0 : 0.0;
        const GpsTime t = GpsTime::fromCalendar({2024, 6, 24, 8, 0, 0.0}) + (k * 1800.0 + shift);
        const auto a = gnss::satelliteState(nav, sat, t - 0.001), b = gnss::satelliteState(nav, sat, t + 0.001);
        ASSERT_TRUE(a && b) << sat.toString();
        const double jump = (b->pos - a->pos - 0.002 * a->vel).norm();
        const double clock = std::abs(b->clock_s - a->clock_s) * kSpeedOfLight;
        worst = std::max({worst, jump, clock});
      }
  EXPECT_LT(worst, 1e-3);
}

TEST(GnssConstellation, BeidouGeoStaysPut) {
  const gnss::NavData nav = nominalConstellations({"C"}, kStart, 7200.0);
  const gnss::SatId c03{System::BDS, 3};
  const auto a = gnss::satelliteState(nav, c03, kStart), b = gnss::satelliteState(nav, c03, kStart + 5400.0);
  ASSERT_TRUE(a && b);
  EXPECT_LT((a->pos - b->pos).norm(), 1.0);
  const Geodetic g = ecefToGeodetic(a->pos);
  EXPECT_NEAR(g.lon / kDeg, 110.5, 1e-6);
  EXPECT_NEAR(g.lat / kDeg, 0.0, 1e-6);
}

TEST(GnssConstellation, NavFileIsDeterministicAndReadable) {
  std::string a, b;
  roundTripNav(nominalConstellations(kAll, kStart, 600.0), a);
  const gnss::NavData nav = roundTripNav(nominalConstellations(kAll, kStart, 600.0), b);
  EXPECT_EQ(a, b);
  // The header date is the earliest record (GPS toe 06:00:00 GPST) in UTC, not the clock.
  EXPECT_NE(a.find("canyon                                  20240624 055942 UTC PGM / RUN BY / DATE"),
            std::string::npos);
  EXPECT_TRUE(nav.gps_iono.valid);
}
