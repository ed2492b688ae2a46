// IMU CSV reader: EuRoC layout, column mappings (units, week + tow, axes) and the malformed
// corpus in tests/imu/malformed (every damage named with file, line and reason).
#include <gtest/gtest.h>

#include <string>

#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "common/time.h"
#include "imu/imu_csv_reader.h"

using namespace canyon;
using namespace canyon::imu;

namespace {

std::string corpus(const std::string& name) { return std::string(CANYON_SOURCE_DIR) + "/tests/imu/malformed/" + name; }

bool anyWarningHas(const Diagnostics& d, std::size_t line, const std::string& text) {
  for (const auto& w : d.warnings())
    if (w.line == line && w.reason.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(ImuCsvReader, ReadsEurocLayout) {
  const std::string text =
      "#timestamp [ns],w_x [rad/s],w_y [rad/s],w_z [rad/s],a_x [m/s^2],a_y [m/s^2],a_z [m/s^2]\n"
      "1403636579758555392,-0.0991,0.1375,0.0223,8.1125,-1.0136,-2.4352\r\n"
      "1403636579763555392, -0.0991 ,0.1396,0.0251,8.1126,-0.9891,-2.5413\n";
  Diagnostics d;
  const ImuLog log = parseImuCsv(text, "data.csv", eurocFormat(), d);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_TRUE(d.warnings().empty());
  EXPECT_EQ(log.samples[0].stamp_ns, 1403636579758555392);
  EXPECT_DOUBLE_EQ(log.samples[1].gyro_b.x(), -0.0991);
  EXPECT_DOUBLE_EQ(log.samples[1].accel_b.z(), -2.5413);
  EXPECT_NEAR(log.timing.rate_hz, 200.0, 1e-9);
}

TEST(ImuCsvReader, MappingConvertsUnitsTimeAndAxes) {
  ImuCsvFormat f;
  f.has_header = true;
  f.comment_prefix.clear();
  f.delimiter = ';';
  f.time = CsvColumn::named("t");
  f.time_unit = TimeUnit::kSeconds;
  f.gyro = {CsvColumn::named("gx"), CsvColumn::named("gy"), CsvColumn::named("gz")};
  f.gyro_unit = GyroUnit::kDegPerSec;
  f.accel = {CsvColumn::at(4), CsvColumn::at(5), CsvColumn::at(6)};
  f.accel_unit = AccelUnit::kStandardGravity;
  f.axis_perm = {1, 0, 2};  // body x = sensor y, body y = sensor x, body z = -sensor z
  f.axis_sign = {1, 1, -1};
  const std::string text =
      "gx [deg/s];gy;gz;t [s];ax;ay;az\n"
      "10;20;30;1234567890.123456789;0.5;0.25;-1\n"
      "10;20;30;1234567890.133456789;0.5;0.25;-1\n";
  Diagnostics d;
  const ImuLog log = parseImuCsv(text, "x.csv", f, d);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[0].stamp_ns, 1234567890123456789);  // exact, no float rounding
  EXPECT_NEAR(log.samples[0].gyro_b.x(), 20 * kDeg, 1e-15);
  EXPECT_NEAR(log.samples[0].gyro_b.y(), 10 * kDeg, 1e-15);
  EXPECT_NEAR(log.samples[0].gyro_b.z(), -30 * kDeg, 1e-15);
  EXPECT_NEAR(log.samples[0].accel_b.x(), 0.25 * kStandardGravity, 1e-12);
  EXPECT_NEAR(log.samples[0].accel_b.z(), kStandardGravity, 1e-12);
  EXPECT_NEAR(log.timing.rate_hz, 100.0, 1e-6);
}

TEST(ImuCsvReader, WeekAndTimeOfWeek) {
  ImuCsvFormat f = eurocFormat();
  f.week = CsvColumn::at(0);
  f.time = CsvColumn::at(1);
  f.time_unit = TimeUnit::kSeconds;
  f.gyro = {CsvColumn::at(2), CsvColumn::at(3), CsvColumn::at(4)};
  f.accel = {CsvColumn::at(5), CsvColumn::at(6), CsvColumn::at(7)};
  Diagnostics d;
  const ImuLog log = parseImuCsv("2268,385980.778684,0,0,0,0,0,9.8\n", "w.csv", f, d);
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_EQ(log.samples[0].stamp_ns, 2268 * kNsPerWeek + 385980778684000);
}

TEST(ImuCsvReader, InconsistentFormatIsAUsageError) {
  ImuCsvFormat f = eurocFormat();
  f.axis_sign = {1, 1, -1};  // mirrored
  Diagnostics d;
  EXPECT_THROW(parseImuCsv("0,0,0,0,0,0,0\n", "m.csv", f, d), UsageError);
  ASSERT_TRUE(imuCsvPreset("vn310"));
  EXPECT_FALSE(imuCsvPreset("nope"));
  for (const auto& n : imuCsvPresetNames()) EXPECT_EQ(imuCsvPreset(n)->validate(), "") << n;
}

TEST(ImuCsvMalformed, TruncatedLastLineIsAWarning) {
  Diagnostics d;
  const ImuLog log = readImuCsv(corpus("truncated.csv"), eurocFormat(), d);
  EXPECT_EQ(log.samples.size(), 10u);
  ASSERT_EQ(d.warnings().size(), 1u);
  EXPECT_EQ(d.warnings()[0].line, 12u);
  EXPECT_NE(d.warnings()[0].reason.find("truncated last line"), std::string::npos);
  EXPECT_NE(d.warnings()[0].toString().find("truncated.csv:12"), std::string::npos) << d.warnings()[0].toString();
}

TEST(ImuCsvMalformed, DuplicatedStampsAreDropped) {
  Diagnostics d;
  const ImuLog log = readImuCsv(corpus("duplicated_stamps.csv"), eurocFormat(), d);
  EXPECT_EQ(log.samples.size(), 10u);
  EXPECT_EQ(log.timing.duplicates, 1u);
  EXPECT_TRUE(anyWarningHas(d, 6, "duplicated time stamp"));
  EXPECT_TRUE(log.timing.gaps.empty());
}

TEST(ImuCsvMalformed, NonMonotonicStampsAreDropped) {
  Diagnostics d;
  const ImuLog log = readImuCsv(corpus("non_monotonic.csv"), eurocFormat(), d);
  EXPECT_EQ(log.samples.size(), 10u);
  EXPECT_EQ(log.timing.non_monotonic, 1u);
  EXPECT_TRUE(anyWarningHas(d, 7, "goes back"));
  for (std::size_t k = 1; k < log.samples.size(); ++k) EXPECT_GT(log.samples[k].stamp_ns, log.samples[k - 1].stamp_ns);
}

TEST(ImuCsvMalformed, GapIsReportedAndSamplesKept) {
  Diagnostics d;
  const ImuLog log = readImuCsv(corpus("gap.csv"), eurocFormat(), d);
  EXPECT_EQ(log.samples.size(), 11u);
  ASSERT_EQ(log.timing.gaps.size(), 1u);
  EXPECT_EQ(log.timing.gaps[0].line, 8u);
  EXPECT_NEAR(log.timing.gaps[0].length_s, 0.025, 1e-12);
  EXPECT_EQ(log.timing.missing_samples, 4u);
  EXPECT_TRUE(anyWarningHas(d, 8, "gap of 0.025"));
}

TEST(ImuCsvMalformed, BadLinesAreWarningsWithLineNumbers) {
  Diagnostics d;
  const ImuLog log = readImuCsv(corpus("bad_lines.csv"), eurocFormat(), d);
  EXPECT_EQ(log.samples.size(), 23u);
  EXPECT_EQ(log.timing.malformed, 2u);
  EXPECT_TRUE(anyWarningHas(d, 7, "gyro field 'abc'"));
  EXPECT_TRUE(anyWarningHas(d, 8, "expected at least 7 fields"));
  EXPECT_TRUE(anyWarningHas(d, 9, "gap"));  // the two dropped lines leave a hole
  // --strict: the first warning becomes an InputError naming the file and line.
  Diagnostics strict(true);
  try {
    readImuCsv(corpus("bad_lines.csv"), eurocFormat(), strict);
    FAIL() << "no InputError in strict mode";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7u);
    EXPECT_NE(std::string(e.what()).find("bad_lines.csv:7"), std::string::npos) << e.what();
  }
}

TEST(ImuCsvMalformed, UnusableFilesAreInputErrors) {
  const std::pair<const char*, const char*> cases[] = {{"garbage.csv", "malformed"},
                                                       {"binary.csv", "binary"},
                                                       {"empty.csv", "empty"},
                                                       {"does_not_exist.csv", "cannot open"}};
  for (const auto& [file, why] : cases) {
    Diagnostics d;
    try {
      readImuCsv(corpus(file), eurocFormat(), d);
      ADD_FAILURE() << file << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(e.file().find(file), std::string::npos);
    }
  }
  // A header without the named columns.
  Diagnostics d;
  EXPECT_THROW(parseImuCsv("a,b,c\n1,2,3\n", "h.csv", vn310Format(), d), InputError);
}
