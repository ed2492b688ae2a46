// .pos writer: exact RTKLIB layout, round trip through our reader, RTKLIB's pos2kml reading it,
// and a real RTKLIB file reproduced column for column.
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "solution/readers.h"
#include "solution/writers.h"
#include "test_helpers.h"

using namespace canyon;
using canyon::test::sampleEpoch;

namespace {

std::string writePos(const std::vector<SolutionEpoch>& epochs, const SolutionInfo& info = {}) {
  std::ostringstream out;
  auto w = makeSolutionWriter(out, SolutionFormat::Pos, info);
  for (const auto& e : epochs) w->write(e);
  w->finish();
  return out.str();
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

}  // namespace

TEST(PosWriter, HeaderAsRtklib) {
  SolutionInfo info;
  info.mode = "rtk";
  info.inputs = {"rover.obs", "base.obs"};
  info.elevation_mask_deg = 15;
  info.systems = "G,E";
  const auto l = lines(writePos({}, info));
  ASSERT_EQ(l.size(), 9u);
  EXPECT_EQ(l[0], "% program   : canyon");
  EXPECT_EQ(l[1], "% inp file  : rover.obs");
  EXPECT_EQ(l[2], "% inp file  : base.obs");
  EXPECT_EQ(l[3], "% pos mode  : rtk");
  EXPECT_EQ(l[4], "% elev mask : 15.0 deg");
  EXPECT_EQ(l[5], "% navi sys  : G,E");
  EXPECT_EQ(l[6], "%");
  EXPECT_EQ(l[7], "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)");
  EXPECT_EQ(l[8], "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)"
                  "  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio");
}

TEST(PosWriter, RowLayoutAndSignedSqrtOffDiagonals) {
  const auto l = lines(writePos({sampleEpoch(0)}));
  // sdn sde sdu, then sign(c) sqrt(|c|) of the en, eu, nu covariances (sampleEpoch's ENU values).
  EXPECT_EQ(l.back(), "2024/06/24 08:20:00.000   35.134699011  136.977575483   104.8619   2  20   0.0025   0.0024"
                      "   0.0069   0.0008  -0.0013  -0.0024   1.00    3.5");
}

TEST(PosWriter, SouthWestAndHeightBelowEllipsoid) {
  SolutionEpoch e;
  e.time = GpsTime::fromWeekTow(2300, 1.5);
  e.pos = geodeticToEcef({-33.5 * kDeg, -70.25 * kDeg, -12.5});
  e.quality = Quality::Single;
  e.num_sats = 7;
  const auto l = lines(writePos({e}));
  EXPECT_EQ(l.back().substr(23, 49), "  -33.500000000  -70.250000000   -12.5000   5   7");
}

TEST(PosWriter, RoundTripToPrintedPrecision) {
  std::vector<SolutionEpoch> in;
  for (int i = 0; i < 50; ++i) in.push_back(sampleEpoch(i));
  std::istringstream s(writePos(in));
  Diagnostics diag(true);
  const auto out = readTrajectory(s, "mem.pos", diag);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].time, in[i].time);
    const Geodetic a = ecefToGeodetic(in[i].pos), b = ecefToGeodetic(out[i].pos);
    EXPECT_NEAR(b.lat / kDeg, a.lat / kDeg, 0.51e-9);
    EXPECT_NEAR(b.lon / kDeg, a.lon / kDeg, 0.51e-9);
    EXPECT_NEAR(b.h, a.h, 0.51e-4);
    EXPECT_EQ(out[i].quality, in[i].quality);
    EXPECT_EQ(out[i].num_sats, in[i].num_sats);
    EXPECT_NEAR(out[i].age_s, in[i].age_s, 0.005);
    EXPECT_NEAR(out[i].ratio, in[i].ratio, 0.05);
    const Eigen::Matrix3d ca = enuCovariance(in[i]), cb = enuCovariance(out[i]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double sa = ca(r, c) < 0 ? -std::sqrt(-ca(r, c)) : std::sqrt(ca(r, c));
        const double sb = cb(r, c) < 0 ? -std::sqrt(-cb(r, c)) : std::sqrt(cb(r, c));
        EXPECT_NEAR(sb, sa, 0.51e-4) << r << c;
      }
  }
}

TEST(PosWriter, ReproducesRealRtklibFile) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  const auto path = *root / "gnss/matrtklib_static_septentrio_2024/rover_rtk.pos";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag(true);
  const auto epochs = readTrajectory(path.string(), diag);
  ASSERT_EQ(epochs.size(), 301u);
  const auto ours = lines(writePos(epochs));
  std::vector<std::string> theirs;
  for (const auto& l : lines(canyon::test::readFile(path)))
    if (!l.empty() && l[0] != '%') theirs.push_back(l);
  ASSERT_EQ(theirs.size(), epochs.size());
  // Our rows are RTKLIB's first 14 columns (RTKLIB's file adds velocity columns).
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    const std::string& row = ours[ours.size() - theirs.size() + i];
    EXPECT_EQ(row, theirs[i].substr(0, row.size())) << "row " << i;
  }
}

TEST(PosWriter, Pos2kmlReadsOurFile) {
  if (!std::filesystem::exists("/usr/bin/pos2kml")) GTEST_SKIP() << "skipped: pos2kml (package rtklib) not installed";
  canyon::test::TempDir dir;
  const auto pos = dir / "track.pos";
  const auto kml = dir / "track.kml";
  std::vector<SolutionEpoch> epochs;
  for (int i = 0; i < 5; ++i) epochs.push_back(sampleEpoch(i));
  {
    auto w = makeSolutionWriter(pos.string(), SolutionInfo{});
    for (const auto& e : epochs) w->write(e);
    w->finish();
  }
  const std::string cmd = fmt::format("/usr/bin/pos2kml -o '{}' '{}' > /dev/null 2>&1", kml.string(), pos.string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string k = canyon::test::readFile(kml);
  ASSERT_FALSE(k.empty());
  std::size_t points = 0;
  for (std::size_t p = k.find("<Point>"); p != std::string::npos; p = k.find("<Point>", p + 1)) ++points;
  EXPECT_EQ(points, epochs.size());
  for (const auto& e : epochs) {
    const Geodetic g = ecefToGeodetic(e.pos);
    const std::string coord = fmt::format("{:.9f},{:.9f}", g.lon / kDeg, g.lat / kDeg);
    EXPECT_NE(k.find(coord), std::string::npos) << coord;
  }
}

TEST(PosWriter, Pos2kmlAlsoReadsOurNmea) {
  if (!std::filesystem::exists("/usr/bin/pos2kml")) GTEST_SKIP() << "skipped: pos2kml (package rtklib) not installed";
  canyon::test::TempDir dir;
  const auto nmea = dir / "track.nmea";
  const auto kml = dir / "track.kml";
  {
    auto w = makeSolutionWriter(nmea.string(), SolutionInfo{});
    for (int i = 0; i < 4; ++i) w->write(sampleEpoch(i));
    w->finish();
  }
  const std::string cmd = fmt::format("/usr/bin/pos2kml -o '{}' '{}' > /dev/null 2>&1", kml.string(), nmea.string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string k = canyon::test::readFile(kml);
  std::size_t points = 0;
  for (std::size_t p = k.find("<Point>"); p != std::string::npos; p = k.find("<Point>", p + 1)) ++points;
  EXPECT_EQ(points, 4u);
  // NMEA keeps 1e-7 arc minutes (2e-9 deg); the first point is the first epoch.
  const std::size_t c = k.find("<coordinates>", k.find("<Point>"));
  ASSERT_NE(c, std::string::npos);
  double lon = 0, lat = 0;
  ASSERT_EQ(std::sscanf(k.c_str() + c, "<coordinates>%lf,%lf", &lon, &lat), 2);
  const Geodetic g = ecefToGeodetic(sampleEpoch(0).pos);
  EXPECT_NEAR(lon, g.lon / kDeg, 3e-9);
  EXPECT_NEAR(lat, g.lat / kDeg, 3e-9);
}
