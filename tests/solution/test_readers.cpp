// Trajectory readers on real files and on every supported variant.
#include <sstream>

#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "solution/readers.h"
#include "solution/writers.h"
#include "test_helpers.h"

using namespace canyon;

namespace {

std::optional<std::filesystem::path> realFile(const std::string& rel) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root || !std::filesystem::exists(*root / rel)) return std::nullopt;
  return *root / rel;
}

Trajectory readText(const std::string& text, Diagnostics& diag, const std::string& name = "mem") {
  std::istringstream in(text);
  return readTrajectoryFile(in, name, diag);
}

constexpr const char* kLlhHeader =
    "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)"
    "  sdeu(m)  sdun(m) age(s)  ratio\n";

}  // namespace

TEST(Readers, RealRtklibPos) {
  const auto p = realFile("gnss/matrtklib_static_septentrio_2024/rover_rtk.pos");
  if (!p) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag(true);
  const Trajectory t = readTrajectoryFile(p->string(), diag);
  EXPECT_EQ(t.format, TrajectoryFormat::RtklibPos);
  ASSERT_EQ(t.epochs.size(), 301u);
  const SolutionEpoch& e = t.epochs.front();
  EXPECT_EQ(e.time, GpsTime::fromWeekTow(2320, 116400.0));
  EXPECT_EQ(t.epochs.back().time, GpsTime::fromWeekTow(2320, 116700.0));
  const Geodetic g = ecefToGeodetic(e.pos);
  EXPECT_NEAR(g.lat / kDeg, 35.134699011, 1e-10);
  EXPECT_NEAR(g.lon / kDeg, 136.977575483, 1e-10);
  EXPECT_NEAR(g.h, 104.8619, 1e-6);
  EXPECT_EQ(e.quality, Quality::Fixed);
  EXPECT_EQ(e.num_sats, 42);
  EXPECT_NEAR(e.ratio, 12.0, 1e-9);
  const Eigen::Matrix3d c = enuCovariance(e);
  EXPECT_NEAR(std::sqrt(c(1, 1)), 0.0024, 1e-9);  // sdn
  EXPECT_NEAR(std::sqrt(c(2, 2)), 0.0069, 1e-9);  // sdu
  EXPECT_NEAR(-std::sqrt(-c(1, 2)), -0.0024, 1e-9);  // sdun
  ASSERT_TRUE(e.has_velocity);  // vn ve vu columns
  const Eigen::Vector3d v = rotEcefToEnu(g.lat, g.lon) * e.vel;
  EXPECT_NEAR(v.y(), 0.00141, 1e-9);
  EXPECT_NEAR(v.x(), -0.00126, 1e-9);
  EXPECT_NEAR(v.z(), -0.01073, 1e-9);
  EXPECT_TRUE(diag.warnings().empty());
}

TEST(Readers, RealUrbanNavGroundTruth) {
  const auto p = realFile("gnss/urbannav_hk_tst_20190428_rover_only/groundTruth_TST.csv");
  if (!p) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag(true);
  const Trajectory t = readTrajectoryFile(p->string(), diag);
  EXPECT_EQ(t.format, TrajectoryFormat::WeekTowCsv);
  ASSERT_EQ(t.epochs.size(), 485u);
  for (const auto& e : t.epochs) EXPECT_EQ(e.time.week(), 2051);
  EXPECT_EQ(t.epochs.front().time, GpsTime::fromWeekTow(2051, 46701));
  EXPECT_EQ(t.epochs.back().time, GpsTime::fromWeekTow(2051, 47185));
  const Geodetic g = ecefToGeodetic(t.epochs.front().pos);
  EXPECT_NEAR(g.lat / kDeg, 22.30115538, 1e-10);
  EXPECT_NEAR(g.lon / kDeg, 114.17900033, 1e-10);
  EXPECT_NEAR(g.h, 6.59589290, 1e-6);
}

TEST(Readers, PosWeekTowTime) {
  Diagnostics diag(true);
  const auto t = readText(
      "%  GPST          latitude(deg) longitude(deg)  height(m)   Q  ns\n"
      "2320 116400.000   35.134699011  136.977575483   104.8619   2  10\n",
      diag);
  ASSERT_EQ(t.epochs.size(), 1u);
  EXPECT_EQ(t.epochs[0].time, GpsTime::fromWeekTow(2320, 116400.0));
  EXPECT_EQ(t.epochs[0].quality, Quality::Float);
}

TEST(Readers, PosUtcHeaderConvertsToGpst) {
  Diagnostics diag(true);
  const auto t = readText(
      "%  UTC                   latitude(deg) longitude(deg)  height(m)   Q  ns\n"
      "2024/06/24 08:19:42.000   35.134699011  136.977575483   104.8619   1  10\n",
      diag);
  ASSERT_EQ(t.epochs.size(), 1u);
  EXPECT_EQ(t.epochs[0].time, GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0}));
}

TEST(Readers, PosEcefVariant) {
  const Eigen::Vector3d p(-3957240.1234, 3310370.8765, 3737530.7001);
  Diagnostics diag(true);
  const auto t = readText(
      "% (x/y/z-ecef=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)\n"
      "%  GPST                      x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)  "
      "sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n"
      "2024/06/24 08:20:00.000  -3957240.1234   3310370.8765   3737530.7001   1  12   0.0100   0.0200   0.0300"
      "  -0.0050   0.0060   0.0070   0.00    8.1\n",
      diag);
  ASSERT_EQ(t.epochs.size(), 1u);
  const SolutionEpoch& e = t.epochs[0];
  EXPECT_LT((e.pos - p).norm(), 1e-9);
  EXPECT_NEAR(e.pos_cov(1, 1), 0.0004, 1e-12);
  EXPECT_NEAR(e.pos_cov(0, 1), -0.000025, 1e-12);
  EXPECT_NEAR(e.pos_cov(1, 2), 0.000036, 1e-12);
  EXPECT_NEAR(e.pos_cov(0, 2), 0.000049, 1e-12);
  EXPECT_NEAR(e.ratio, 8.1, 1e-12);
}

TEST(Readers, PosDmsVariant) {
  Diagnostics diag(true);
  const auto t = readText(
      "%  GPST                  latitude(d'\")   longitude(d'\")  height(m)   Q  ns\n"
      "2024/06/24 08:20:00.000   -0 30 00.00000  136 58 39.27174   104.8619   5   8\n",
      diag);
  ASSERT_EQ(t.epochs.size(), 1u);
  const Geodetic g = ecefToGeodetic(t.epochs[0].pos);
  EXPECT_NEAR(g.lat / kDeg, -0.5, 1e-10);
  EXPECT_NEAR(g.lon / kDeg, 136.0 + 58.0 / 60.0 + 39.27174 / 3600.0, 1e-10);
}

TEST(Readers, PosWithoutHeaderOrQuality) {
  Diagnostics diag(true);
  const auto t = readText("2024/06/24 08:20:00.000 35.1 136.9 100.0\n2024/06/24 08:20:01.000 35.1 136.9 100.0\n", diag);
  ASSERT_EQ(t.epochs.size(), 2u);
  EXPECT_EQ(t.epochs[0].quality, Quality::Single);
}

TEST(Readers, PosEnuBaselineIsRejected) {
  Diagnostics diag;
  EXPECT_THROW(readTrajectory(canyon::test::dataFile("malformed/trajectory/enu_baseline.pos"), diag), InputError);
}

TEST(Readers, TruthCsvHeaderAndRowRoundTrip) {
  std::string text = std::string(kTruthCsvHeader) + "\n";
  std::vector<SolutionEpoch> in;
  for (int i = 0; i < 5; ++i) {
    SolutionEpoch e = canyon::test::sampleEpoch(i);
    e.has_attitude = true;
    in.push_back(e);
    text += truthCsvRow(e) + "\n";
  }
  Diagnostics diag(true);
  const auto t = readText(text, diag, "truth.csv");
  EXPECT_EQ(t.format, TrajectoryFormat::TruthCsv);
  ASSERT_EQ(t.epochs.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(t.epochs[i].time, in[i].time);
    EXPECT_LT((t.epochs[i].pos - in[i].pos).cwiseAbs().maxCoeff(), 0.51e-4);
    EXPECT_LT((t.epochs[i].vel - in[i].vel).cwiseAbs().maxCoeff(), 0.51e-4);
    EXPECT_TRUE(t.epochs[i].has_velocity);
    EXPECT_TRUE(t.epochs[i].has_attitude);
    EXPECT_NEAR(t.epochs[i].q_enu_body.angularDistance(in[i].q_enu_body), 0.0, 1e-8);
  }
}

TEST(Readers, TruthCsvFromLatLonWhenNoEcef) {
  Diagnostics diag(true);
  const auto t = readText("#timestamp [ns],lat,lon,h\n1000000000000000000,22.3,114.1,5.0\n", diag);
  ASSERT_EQ(t.epochs.size(), 1u);
  EXPECT_EQ(t.epochs[0].time.ns, 1000000000000000000);
  EXPECT_NEAR(ecefToGeodetic(t.epochs[0].pos).lat / kDeg, 22.3, 1e-10);
  EXPECT_FALSE(t.epochs[0].has_velocity);
}

TEST(Readers, FileThatCannotBeOpened) {
  Diagnostics diag;
  EXPECT_THROW(readTrajectory("/nonexistent/solution.pos", diag), InputError);
  EXPECT_THROW(readTrajectory(std::string(CANYON_SOURCE_DIR) + "/tests", diag), InputError);
}
