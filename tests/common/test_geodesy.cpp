#include <gtest/gtest.h>

#include <random>

#include "common/geodesy.h"

using namespace canyon;

TEST(Geodesy, RoundTripGeodeticEcef) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lat(-89.9, 89.9), lon(-180, 180), h(-500, 20000);
  for (int i = 0; i < 1000; ++i) {
    const Geodetic g{lat(rng) * kDeg, lon(rng) * kDeg, h(rng)};
    const Geodetic r = ecefToGeodetic(geodeticToEcef(g));
    EXPECT_NEAR(r.lat, g.lat, 1e-11);
    EXPECT_NEAR(r.lon, g.lon, 1e-11);
    EXPECT_NEAR(r.h, g.h, 1e-4);
  }
}

TEST(Geodesy, KnownStation) {
  // Hong Kong UrbanNav header position; reference values from an independent Bowring iteration.
  const Geodetic g = ecefToGeodetic({-2419215.8865, 5385498.5603, 2405403.6314});
  EXPECT_NEAR(g.lat / kDeg, 22.3020198917, 1e-9);
  EXPECT_NEAR(g.lon / kDeg, 114.1900581722, 1e-9);
  EXPECT_NEAR(g.h, 41.5116327, 1e-4);
}

TEST(Geodesy, EnuAndElevation) {
  const Eigen::Vector3d o = geodeticToEcef({35.0 * kDeg, 137.0 * kDeg, 100.0});
  const Eigen::Vector3d up = geodeticToEcef({35.0 * kDeg, 137.0 * kDeg, 1100.0});
  const Eigen::Vector3d enu = ecefToEnu(up, o);
  EXPECT_NEAR(enu.x(), 0.0, 1e-6);
  EXPECT_NEAR(enu.y(), 0.0, 1e-6);
  EXPECT_NEAR(enu.z(), 1000.0, 1e-6);
  EXPECT_NEAR(azimuthElevation(o, up).el, kPi / 2, 1e-9);
  const Eigen::Vector3d e = enuToEcef({100, 200, 5}, o);
  EXPECT_TRUE(ecefToEnu(e, o).isApprox(Eigen::Vector3d(100, 200, 5), 1e-9));
  const AzEl ae = azimuthElevation(o, enuToEcef({1000, 0, 0}, o));
  EXPECT_NEAR(ae.az, kPi / 2, 1e-6);
}
