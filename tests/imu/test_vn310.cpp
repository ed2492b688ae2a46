// The real VectorNav VN-310 static log (shared data, INSTINCT test set; see SOURCES.md there):
// the "vn310" preset reads it, the timing checks find its one gap, the static figures are
// plausible, and the alignment is stable. Skipped when the shared data is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "common/time.h"
#include "imu/earth_model.h"
#include "imu/imu_csv_reader.h"
#include "imu/static_alignment.h"

using namespace canyon;
using namespace canyon::imu;

namespace {

// The recording site, from the VN-310 GNSS fix in vn310-gnss.csv (48.78066 N, 9.17150 E, 329 m).
constexpr double kStuttgartLat = 48.78066 * kDeg;
constexpr double kStuttgartH = 329.2;

std::optional<std::filesystem::path> vn310Csv() {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) return std::nullopt;
  const auto p = *root / "imu" / "instinct_vn310_reachm2_static_20230629" / "vn310-imu.csv";
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p;
}

}  // namespace

TEST(Vn310, ReadsWithPresetAndChecksTiming) {
  const auto path = vn310Csv();
  if (!path) GTEST_SKIP() << "skipped: data not found";
  Diagnostics d;
  const ImuLog log = readImuCsv(path->string(), *imuCsvPreset("vn310"), d);
  EXPECT_EQ(log.timing.lines, 1638u);
  EXPECT_EQ(log.samples.size(), 1638u);
  EXPECT_EQ(log.timing.malformed + log.timing.duplicates + log.timing.non_monotonic, 0u);
  EXPECT_NEAR(log.timing.rate_hz, 50.0, 1e-9);
  // The median interval agrees with the nominal 50 Hz.
  ImuCsvFormat f = *imuCsvPreset("vn310");
  f.nominal_rate_hz = 0.0;
  Diagnostics d2;
  EXPECT_NEAR(readImuCsv(path->string(), f, d2).timing.rate_hz, 50.0, 0.01);
  // One gap of ~0.285 s (about 13 samples) at file line 503.
  ASSERT_EQ(log.timing.gaps.size(), 1u);
  EXPECT_EQ(log.timing.gaps[0].line, 503u);
  EXPECT_NEAR(log.timing.gaps[0].length_s, 0.285, 0.002);
  EXPECT_EQ(d.warnings().size(), 1u);
  EXPECT_NEAR(log.timing.span_s, 33.0, 0.05);
  EXPECT_EQ(GpsTime{log.samples.front().stamp_ns}.week(), 2268);
  EXPECT_NEAR(GpsTime{log.samples.front().stamp_ns}.tow(), 385980.778684, 1e-6);
  std::cout << "VN-310: " << log.samples.size() << " samples, " << log.timing.rate_hz << " Hz, span "
            << log.timing.span_s << " s, gaps " << log.timing.gaps.size() << " (" << log.timing.gaps[0].length_s
            << " s, ~" << log.timing.missing_samples << " missing)\n";
}

TEST(Vn310, StaticFiguresAndAlignment) {
  const auto path = vn310Csv();
  if (!path) GTEST_SKIP() << "skipped: data not found";
  Diagnostics d;
  const ImuSamples s = readImuCsv(path->string(), *imuCsvPreset("vn310"), d).samples;
  // The whole log is one stationary interval (the gap does not split it: windows are by time).
  const auto iv = detectStationary(s);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_GT(iv[0].end - iv[0].begin, s.size() * 9 / 10);

  AlignmentOptions opt;
  opt.latitude = kStuttgartLat;
  const auto a = alignStatic(s, 0, s.size(), opt);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->accel_norm, normalGravity(kStuttgartLat, kStuttgartH), 0.05);  // ~9.8 m/s^2
  EXPECT_GT(a->mean_accel.z(), 9.7);                                      // z up after the preset
  EXPECT_LT(a->mean_gyro.norm(), 0.01);                                   // rad/s: bias-sized
  EXPECT_LT(std::abs(a->roll), 10 * kDeg);
  EXPECT_LT(std::abs(a->pitch), 10 * kDeg);
  // Stable: the two halves agree to a few hundredths of a degree.
  const auto h1 = alignStatic(s, 0, s.size() / 2, opt), h2 = alignStatic(s, s.size() / 2, s.size(), opt);
  ASSERT_TRUE(h1 && h2);
  EXPECT_NEAR(h1->roll, h2->roll, 0.05 * kDeg);
  EXPECT_NEAR(h1->pitch, h2->pitch, 0.05 * kDeg);
  EXPECT_LT((h1->gyro_bias - h2->gyro_bias).norm(), 2e-4);
  std::cout.precision(6);
  std::cout << "VN-310 static: |f| " << a->accel_norm << " m/s^2, accel std " << a->accel_std.transpose()
            << ", gyro mean " << a->mean_gyro.transpose() << " rad/s, gyro std " << a->gyro_std.transpose()
            << ", bias (vertical Earth rate removed) " << a->gyro_bias.transpose() << ", roll " << a->roll / kDeg
            << " deg, pitch " << a->pitch / kDeg << " deg (halves: " << h1->roll / kDeg << "/" << h2->roll / kDeg
            << ", " << h1->pitch / kDeg << "/" << h2->pitch / kDeg << ")\n";
}
