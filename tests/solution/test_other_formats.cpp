// .csv round trip, NMEA sentences and .tum lines.
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solution/readers.h"
#include "solution/writers.h"
#include "test_helpers.h"

using namespace canyon;
using canyon::test::sampleEpoch;

namespace {

std::string writeAll(SolutionFormat f, const std::vector<SolutionEpoch>& epochs) {
  std::ostringstream out;
  auto w = makeSolutionWriter(out, f, SolutionInfo{});
  for (const auto& e : epochs) w->write(e);
  w->finish();
  return out.str();
}

// Recomputes the checksum of "$BODY*HH".
bool checksumValid(const std::string& s) {
  const auto star = s.rfind('*');
  if (s.empty() || s[0] != '$' || star == std::string::npos || star + 3 != s.size()) return false;
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(s[i]);
  return fmt::format("{:02X}", sum) == s.substr(star + 1);
}

std::vector<std::string> fields(const std::string& sentence) {
  std::vector<std::string> f;
  std::string body = sentence.substr(1, sentence.rfind('*') - 1);
  std::istringstream in(body);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  if (!body.empty() && body.back() == ',') f.emplace_back();
  return f;
}

SolutionEpoch at(double lat_deg, double lon_deg, double h, Quality q) {
  SolutionEpoch e;
  e.time = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 18.0});  // 08:20:00 UTC
  e.pos = geodeticToEcef({lat_deg * kDeg, lon_deg * kDeg, h});
  e.quality = q;
  e.num_sats = 9;
  return e;
}

}  // namespace

TEST(CsvWriter, HeaderAndEmptyFieldsForAbsentValues) {
  SolutionEpoch e = sampleEpoch(1);  // odd: no attitude
  e.has_velocity = false;
  std::istringstream in(writeAll(SolutionFormat::Csv, {e}));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, kSolutionCsvHeader);
  EXPECT_TRUE(row.ends_with(",,,")) << row;
  EXPECT_NE(row.find(",,,,"), std::string::npos) << "velocity fields empty: " << row;
}

TEST(CsvWriter, RoundTripToPrintedPrecision) {
  std::vector<SolutionEpoch> in;
  for (int i = 0; i < 20; ++i) in.push_back(sampleEpoch(i));
  in[5].has_velocity = false;
  std::istringstream s(writeAll(SolutionFormat::Csv, in));
  Diagnostics diag(true);
  const Trajectory t = readTrajectoryFile(s, "mem.csv", diag);
  EXPECT_EQ(t.format, TrajectoryFormat::CanyonCsv);
  ASSERT_EQ(t.epochs.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SolutionEpoch &a = in[i], &b = t.epochs[i];
    EXPECT_EQ(b.time, a.time);
    EXPECT_LT((b.pos - a.pos).cwiseAbs().maxCoeff(), 0.51e-4);
    EXPECT_EQ(b.has_velocity, a.has_velocity);
    if (a.has_velocity) {
      EXPECT_LT((b.vel - a.vel).cwiseAbs().maxCoeff(), 0.51e-4);
    }
    EXPECT_EQ(b.has_attitude, a.has_attitude);
    if (a.has_attitude) {
      EXPECT_NEAR(b.q_enu_body.angularDistance(a.q_enu_body), 0.0, 1e-8);
    }
    EXPECT_EQ(b.quality, a.quality);
    EXPECT_EQ(b.num_sats, a.num_sats);
    EXPECT_EQ(b.num_fixed, a.num_fixed);
    EXPECT_NEAR(b.ratio, a.ratio, 0.005);
    EXPECT_NEAR(b.age_s, a.age_s, 0.005);
    EXPECT_NEAR(b.gdop, a.gdop, 0.005);
    EXPECT_NEAR(b.clock_drift_mps, a.clock_drift_mps, 0.51e-4);
    const Eigen::Matrix3d ca = enuCovariance(a), cb = enuCovariance(b);
    EXPECT_NEAR(std::sqrt(cb(0, 0)), std::sqrt(ca(0, 0)), 0.51e-4);
    EXPECT_NEAR(std::sqrt(cb(2, 2)), std::sqrt(ca(2, 2)), 0.51e-4);
    EXPECT_NEAR(-std::sqrt(-cb(1, 2)), -std::sqrt(-ca(1, 2)), 0.51e-4);
  }
}

TEST(Nmea, ChecksumOfKnownSentence) {
  // The GGA example of the NMEA 0183 literature, checksum 47.
  EXPECT_EQ(nmeaSentence("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
            "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47");
}

TEST(Nmea, GgaFixQualityMapping) {
  EXPECT_EQ(ggaFixQuality(Quality::Fixed), 4);
  EXPECT_EQ(ggaFixQuality(Quality::Float), 5);
  EXPECT_EQ(ggaFixQuality(Quality::Single), 1);
  EXPECT_EQ(ggaFixQuality(Quality::Dgnss), 2);
  EXPECT_EQ(ggaFixQuality(Quality::DeadReckoning), 6);
  EXPECT_EQ(ggaFixQuality(Quality::None), 0);
  const auto f = fields(nmeaGga(at(35.5, 139.75, 50.0, Quality::Float)));
  EXPECT_EQ(f[6], "5");
}

TEST(Nmea, GgaFieldsInUtc) {
  SolutionEpoch e = at(35.5, -139.75, 50.25, Quality::Fixed);
  e.gdop = 1.26;
  e.age_s = 2.0;
  const std::string s = nmeaGga(e);
  EXPECT_TRUE(checksumValid(s)) << s;
  const auto f = fields(s);
  ASSERT_EQ(f.size(), 15u) << s;
  EXPECT_EQ(f[0], "GPGGA");
  EXPECT_EQ(f[1], "082000.00");  // 18 leap seconds before GPST
  EXPECT_EQ(f[2], "3530.0000000");
  EXPECT_EQ(f[3], "N");
  EXPECT_EQ(f[4], "13945.0000000");
  EXPECT_EQ(f[5], "W");
  EXPECT_EQ(f[6], "4");
  EXPECT_EQ(f[7], "09");
  EXPECT_EQ(f[8], "1.3");  // HDOP from gdop
  EXPECT_EQ(f[9], "50.2500");
  EXPECT_EQ(f[11], "0.000");
  EXPECT_EQ(f[13], "2.0");
}

TEST(Nmea, MinutesRoundingCarriesIntoDegrees) {
  SolutionEpoch e = at(10.0 + 59.999999999 / 60.0, 0.5, 0.0, Quality::Single);
  EXPECT_EQ(fields(nmeaGga(e))[2], "1100.0000000");
  e.time = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 17.996});
  EXPECT_EQ(fields(nmeaGga(e))[1], "082000.00");
}

TEST(Nmea, RmcSpeedCourseDateAndMode) {
  SolutionEpoch e = at(-20.0, 30.0, 5.0, Quality::Fixed);
  const Geodetic g = ecefToGeodetic(e.pos);
  e.vel = rotEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(10.0, 0.0, 0.0);  // due east
  e.has_velocity = true;
  const std::string s = nmeaRmc(e);
  EXPECT_TRUE(checksumValid(s)) << s;
  const auto f = fields(s);
  ASSERT_EQ(f.size(), 13u) << s;
  EXPECT_EQ(f[1], "082000.00");
  EXPECT_EQ(f[2], "A");
  EXPECT_EQ(f[3], "2000.0000000");
  EXPECT_EQ(f[4], "S");
  EXPECT_EQ(f[7], "19.438");  // 10 m/s in knots
  EXPECT_EQ(f[8], "90.00");
  EXPECT_EQ(f[9], "240624");
  EXPECT_EQ(f[12], "R");
}

TEST(Nmea, NoSolutionIsVoid) {
  const SolutionEpoch e = at(1.0, 2.0, 3.0, Quality::None);
  EXPECT_EQ(fields(nmeaGga(e))[6], "0");
  EXPECT_EQ(fields(nmeaRmc(e))[2], "V");
  EXPECT_TRUE(checksumValid(nmeaGga(e)));
  EXPECT_TRUE(checksumValid(nmeaRmc(e)));
}

TEST(Nmea, WriterGivesRmcAndGgaWithCrlf) {
  const std::string out = writeAll(SolutionFormat::Nmea, {sampleEpoch(0), sampleEpoch(1)});
  std::istringstream in(out);
  std::vector<std::string> l;
  for (std::string x; std::getline(in, x);) {
    ASSERT_TRUE(!x.empty() && x.back() == '\r');
    x.pop_back();
    EXPECT_TRUE(checksumValid(x)) << x;
    l.push_back(x);
  }
  ASSERT_EQ(l.size(), 4u);
  EXPECT_TRUE(l[0].starts_with("$GPRMC,"));
  EXPECT_TRUE(l[1].starts_with("$GPGGA,"));
}

TEST(Tum, LocalEnuAtFirstEpoch) {
  SolutionEpoch a = at(35.0, 139.0, 40.0, Quality::Fixed);
  a.time = GpsTime{1403123456123456789};
  SolutionEpoch none = a;
  none.quality = Quality::None;
  SolutionEpoch b = a;
  b.time = a.time + 0.1;
  b.pos = enuToEcef({1.0, 2.0, 3.0}, a.pos);
  b.q_enu_body = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
  b.has_attitude = true;
  std::istringstream in(writeAll(SolutionFormat::Tum, {a, none, b}));
  std::string l1, l2, l3;
  std::getline(in, l1);
  std::getline(in, l2);
  EXPECT_FALSE(std::getline(in, l3)) << "the epoch without a solution is skipped";
  EXPECT_EQ(l1, "1403123456.123457 0.0000 0.0000 0.0000 0.0000000 0.0000000 0.0000000 1.0000000");
  EXPECT_EQ(l2, "1403123456.223457 1.0000 2.0000 3.0000 0.5000000 0.5000000 0.5000000 0.5000000");
}

TEST(Writers, FormatForPath) {
  EXPECT_EQ(formatForPath("a/b.pos"), SolutionFormat::Pos);
  EXPECT_EQ(formatForPath("x.CSV"), SolutionFormat::Csv);
  EXPECT_EQ(formatForPath("x.nmea"), SolutionFormat::Nmea);
  EXPECT_EQ(formatForPath("x.tum"), SolutionFormat::Tum);
  EXPECT_FALSE(formatForPath("x.kml"));
  EXPECT_FALSE(formatForPath("noext"));
  EXPECT_THROW(makeSolutionWriter("out.kml", SolutionInfo{}), UsageError);
  EXPECT_THROW(makeSolutionWriter("/nonexistent-dir/out.pos", SolutionInfo{}), std::runtime_error);
}
