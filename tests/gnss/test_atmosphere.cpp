// Ionosphere, troposphere and Sagnac range models against hand-computed values.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/geodesy.h"
#include "gnss/atmosphere.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {

// ION ALPHA / ION BETA of rtklib_geonet_0759_3040_2005/07590920.05n (RINEX 2.10 header).
Klobuchar geonetKlobuchar() {
  Klobuchar k;
  k.alpha = {1.1180e-08, 1.4900e-08, -5.9600e-08, -5.9600e-08};
  k.beta = {8.8060e+04, 1.6380e+04, -1.9660e+05, -1.3110e+05};
  k.valid = true;
  return k;
}

// GEONET 0759 header position.
Geodetic station0759() {
  return ecefToGeodetic(Eigen::Vector3d(-3976219.5082, 3382372.5671, 3652512.9849));
}

// 2005-04-02 04:00:00 GPST (Saturday), local time at the station near 13:20.
GpsTime dayTime() { return GpsTime::fromCalendar({2005, 4, 2, 4, 0, 0.0}); }

}  // namespace

TEST(Klobuchar, NightTimeIsTheConstantTermTimesObliquity) {
  const Klobuchar k = geonetKlobuchar();
  const GpsTime night = dayTime() - 12 * 3600.0;
  const double d = klobucharDelay(k, night, station0759(), AzEl{0.0, kPi / 2});
  const double f = 1.0 + 16.0 * std::pow(0.53 - 0.5, 3.0);
  EXPECT_NEAR(d, kSpeedOfLight * 5e-9 * f, 1e-9);
}

TEST(Klobuchar, GeonetCoefficientsDaytimeKnownValues) {
  // Reference values evaluated independently from IS-GPS-200 20.3.3.5.2.5 (Figure 20-4).
  const Klobuchar k = geonetKlobuchar();
  EXPECT_NEAR(klobucharDelay(k, dayTime(), station0759(), AzEl{60.0 * kDeg, 30.0 * kDeg}),
              8.8921, 2e-3);
  EXPECT_NEAR(klobucharDelay(k, dayTime(), station0759(), AzEl{0.0, 90.0 * kDeg}), 5.0206, 2e-3);
  EXPECT_NEAR(klobucharDelay(k, dayTime(), station0759(), AzEl{200.0 * kDeg, 5.0 * kDeg}),
              14.9336, 5e-3);
}

TEST(Klobuchar, MagnitudeAndObliquityAreSensible) {
  const Klobuchar k = geonetKlobuchar();
  const Geodetic rx = station0759();
  for (double hour = 0; hour < 24; hour += 1.0) {
    const GpsTime t = GpsTime::fromCalendar({2005, 4, 2, 0, 0, 0.0}) + hour * 3600.0;
    const double zen = klobucharDelay(k, t, rx, AzEl{0.0, kPi / 2});
    const double low = klobucharDelay(k, t, rx, AzEl{0.0, 5.0 * kDeg});
    EXPECT_GE(zen, 1.4);
    EXPECT_LT(zen, 10.0);
    EXPECT_GT(low, 2.0 * zen);  // obliquity at 5 deg is about 3
  }
}

TEST(Klobuchar, InvalidCoefficientsOrNegativeElevationGiveZero) {
  Klobuchar k = geonetKlobuchar();
  EXPECT_EQ(klobucharDelay(k, dayTime(), station0759(), AzEl{0.0, -0.1}), 0.0);
  k.valid = false;
  EXPECT_EQ(klobucharDelay(k, dayTime(), station0759(), AzEl{0.0, 1.0}), 0.0);
  EXPECT_EQ(klobucharDelayBds(k, dayTime(), station0759(), AzEl{0.0, 1.0}), 0.0);
}

TEST(KlobucharBds, KnownValuesAndNightTerm) {
  // Same coefficients evaluated with the BDS-SIS-ICD 5.2.4.7 model (independent evaluation).
  const Klobuchar k = geonetKlobuchar();
  EXPECT_NEAR(klobucharDelayBds(k, dayTime(), station0759(), AzEl{60.0 * kDeg, 30.0 * kDeg}),
              8.3920, 2e-3);
  EXPECT_NEAR(klobucharDelayBds(k, dayTime(), station0759(), AzEl{0.0, 90.0 * kDeg}), 4.8467,
              2e-3);
  // Night at zenith: 5 ns, obliquity 1.
  EXPECT_NEAR(klobucharDelayBds(k, dayTime() - 12 * 3600.0, station0759(), AzEl{0.0, kPi / 2}),
              kSpeedOfLight * 5e-9, 1e-9);
}

TEST(Saastamoinen, SeaLevelZenithDelays) {
  double zhd = 0, zwd = 0;
  saastamoinenZenith(Geodetic{45.0 * kDeg, 0.0, 0.0}, 0.7, zhd, zwd);
  // cos(2 * 45 deg) = 0: zhd = 0.0022768 * 1013.25 hPa.
  EXPECT_NEAR(zhd, 0.0022768 * 1013.25, 1e-9);
  EXPECT_GT(zwd, 0.05);
  EXPECT_LT(zwd, 0.25);
  EXPECT_GT(zhd + zwd, 2.3);
  EXPECT_LT(zhd + zwd, 2.5);
  double zhd_dry = 0, zwd_dry = 0;
  saastamoinenZenith(Geodetic{45.0 * kDeg, 0.0, 0.0}, 0.0, zhd_dry, zwd_dry);
  EXPECT_EQ(zwd_dry, 0.0);
}

TEST(Saastamoinen, DelayDecreasesWithHeight) {
  double z0 = 0, w0 = 0, z1 = 0, w1 = 0;
  saastamoinenZenith(Geodetic{35.0 * kDeg, 0.0, 0.0}, 0.7, z0, w0);
  saastamoinenZenith(Geodetic{35.0 * kDeg, 0.0, 2000.0}, 0.7, z1, w1);
  EXPECT_LT(z1, z0);
  EXPECT_NEAR(z1 / z0, 0.79, 0.02);  // pressure at 2 km is ~79 % of sea level
}

TEST(Niell, MappingFunctionShape) {
  const GpsTime t = GpsTime::fromCalendar({2024, 6, 24, 8, 0, 0.0});
  const Geodetic rx{35.0 * kDeg, 137.0 * kDeg, 100.0};
  double md = 0, mw = 0;
  niellMapping(t, rx, kPi / 2, md, mw);
  EXPECT_NEAR(md, 1.0, 1e-9);
  EXPECT_NEAR(mw, 1.0, 1e-9);
  niellMapping(t, rx, 60.0 * kDeg, md, mw);
  EXPECT_NEAR(md, 1.0 / std::sin(60.0 * kDeg), 2e-3);
  EXPECT_NEAR(mw, 1.0 / std::sin(60.0 * kDeg), 2e-3);
  niellMapping(t, rx, 5.0 * kDeg, md, mw);
  EXPECT_GT(md, 9.8);
  EXPECT_LT(md, 10.6);
  EXPECT_GT(mw, 10.0);
  EXPECT_LT(mw, 11.2);
  niellMapping(t, rx, 3.0 * kDeg, md, mw);
  EXPECT_GT(md, 14.0);  // grows fast towards the horizon
}

TEST(Niell, SouthernHemisphereSeasonIsShiftedHalfAYear) {
  const Geodetic north{45.0 * kDeg, 0.0, 0.0}, south{-45.0 * kDeg, 0.0, 0.0};
  double mn = 0, ms = 0, w = 0;
  niellMapping(GpsTime::fromCalendar({2020, 1, 28, 0, 0, 0.0}), north, 5.0 * kDeg, mn, w);
  niellMapping(GpsTime::fromCalendar({2020, 7, 29, 0, 0, 0.0}), south, 5.0 * kDeg, ms, w);
  EXPECT_NEAR(mn, ms, 2e-3);
}

TEST(TropoDelay, SlantIsZenithTimesMapping) {
  const GpsTime t = GpsTime::fromCalendar({2024, 6, 24, 8, 0, 0.0});
  const Geodetic rx{35.0 * kDeg, 137.0 * kDeg, 100.0};
  double zhd = 0, zwd = 0, md = 0, mw = 0;
  saastamoinenZenith(rx, 0.7, zhd, zwd);
  niellMapping(t, rx, 20.0 * kDeg, md, mw);
  EXPECT_NEAR(tropoDelay(t, rx, AzEl{1.0, 20.0 * kDeg}), zhd * md + zwd * mw, 1e-12);
  EXPECT_NEAR(tropoDelay(t, rx, AzEl{0.0, kPi / 2}), zhd + zwd, 1e-12);
  EXPECT_EQ(tropoDelay(t, rx, AzEl{0.0, -0.01}), 0.0);
  EXPECT_EQ(tropoDelay(t, Geodetic{0.0, 0.0, 50000.0}, AzEl{0.0, 1.0}), 0.0);
}

TEST(Sagnac, MatchesRotationOfTheSatelliteDuringTravel) {
  const Eigen::Vector3d rx = geodeticToEcef(Geodetic{35.0 * kDeg, 137.0 * kDeg, 50.0});
  const Eigen::Vector3d sats[] = {{-12.0e6, 15.0e6, 18.0e6}, {-20.0e6, 5.0e6, 16.0e6},
                                  {2.0e6, 20.0e6, 17.0e6}};
  for (const auto& s : sats) {
    // Express the satellite's ECEF transmission position in the ECEF frame of reception.
    double tau = (s - rx).norm() / kSpeedOfLight;
    double rho = 0;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d s_rot = Eigen::AngleAxisd(-kOmegaEarth * tau, Eigen::Vector3d::UnitZ()) * s;
      rho = (s_rot - rx).norm();
      tau = rho / kSpeedOfLight;
    }
    EXPECT_NEAR(geometricRange(s, rx), rho, 1e-3);
    EXPECT_GT(std::abs(geometricRange(s, rx) - (s - rx).norm()), 1.0);  // correction is tens of m
  }
}

TEST(Sagnac, RangeRateIsTheTimeDerivativeOfRange) {
  const Eigen::Vector3d rx = geodeticToEcef(Geodetic{35.0 * kDeg, 137.0 * kDeg, 50.0});
  const Eigen::Vector3d s(-12.0e6, 15.0e6, 18.0e6), vs(1500.0, -2200.0, 1800.0);
  const Eigen::Vector3d vr(12.0, -7.0, 0.5);
  const double dt = 0.5;
  const double fd = (geometricRange(s + vs * dt, rx + vr * dt) -
                     geometricRange(s - vs * dt, rx - vr * dt)) / (2 * dt);
  EXPECT_NEAR(geometricRangeRate(s, vs, rx, vr), fd, 1e-5);
}
