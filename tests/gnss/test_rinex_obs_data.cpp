// The RINEX observation reader on every real observation file of the shared data set
// (../shared/data or $CANYON_DATA). Expected values were read off the files by eye.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/data_paths.h"
#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

namespace fs = std::filesystem;

struct Expected {
  std::string path;  // under the data root
  std::size_t epochs;
  CalendarTime first, last;  // GPST
  std::size_t first_sats;
  SatId sat;  // first satellite of the first epoch
  char band, attr;
  double code_m, phase_cyc;
  uint8_t ssi;
  Eigen::Vector3d approx_pos;
  char sys;                        // a system and
  std::vector<std::string> types;  // its observation types
};

const std::vector<Expected>& table() {
  static const std::vector<Expected> t{
      {"gnss/matrtklib_static_septentrio_2024/rover.obs",
       301,
       {2024, 6, 24, 8, 20, 0.0},
       {2024, 6, 24, 8, 25, 0.0},
       57,
       {System::BDS, 1},
       '2',
       'I',
       36842422.530,
       191848164.080,
       7,
       {-3817680.9841, 3562840.0688, 3650158.4543},
       'R',
       {"X1", "C1C", "L1C", "D1C", "S1C", "C2C", "L2C", "D2C", "S2C"}},
      {"gnss/matrtklib_static_septentrio_2024/base.obs",
       301,
       {2024, 6, 24, 8, 20, 0.0},
       {2024, 6, 24, 8, 25, 0.0},
       57,
       {System::BDS, 1},
       '2',
       'I',
       36689218.704,
       191050392.041,
       7,
       {-3817680.727, 3562839.5216, 3650159.2407},
       'E',
       {"X1", "C1C", "L1C", "D1C", "S1C", "C5Q", "L5Q", "D5Q", "S5Q", "C7Q", "L7Q", "D7Q", "S7Q"}},
      {"gnss/rtklib_geonet_0759_3040_2005/07590920.05o",
       120,
       {2005, 4, 2, 0, 0, 0.0},
       {2005, 4, 2, 0, 59, 30.005},
       8,
       {System::GPS, 3},
       '1',
       'C',
       24767686.375,
       55923622.160,
       0,
       {-3976219.5082, 3382372.5671, 3652512.9849},
       'G',
       {"L1C", "C1C", "L2W", "C2W"}},
      {"gnss/rtklib_geonet_0759_3040_2005/30400920.05o",
       120,
       {2005, 4, 2, 0, 0, 0.0},
       {2005, 4, 2, 0, 59, 29.996},
       9,
       {System::GPS, 3},
       '1',
       'C',
       24801780.917,
       -41706426.668,
       0,
       {-3978242.4348, 3382841.1715, 3649902.7667},
       'G',
       {"L1C", "C1C", "L2W", "C2W"}},
      {"gnss/urbannav_hk_tst_20190428_rover_only/COM3_190428_124409.obs",
       1760,
       {2019, 4, 28, 12, 44, 33.997},
       {2019, 4, 28, 13, 13, 53.001},
       8,
       {System::GPS, 2},
       '1',
       'C',
       21600712.022,
       113512506.876,
       0,
       {-2419215.8865, 5385498.5603, 2405403.6314},
       'C',
       {"C2I", "L2I", "D2I", "S2I"}},
      // The header's TIME OF LAST OBS says 11:26:00.895, but the file's data ends at 11:13:42.994.
      {"imu/instinct_vn310_reachm2_static_20230629/reach-m2-01_raw_202306291111.23O",
       610,
       {2023, 6, 29, 11, 12, 42.094},
       {2023, 6, 29, 11, 13, 42.994},
       34,
       {System::GPS, 1},
       '1',
       'C',
       21487708.882,
       112918674.584,
       2,
       {4157198.3767, 671195.0626, 4774772.0490},
       'E',
       {"C1X", "L1X", "D1X", "S1X", "C7X", "L7X", "D7X", "S7X"}},
  };
  return t;
}

std::optional<fs::path> data() { return dataRoot(CANYON_SOURCE_DIR); }

bool isObsFile(const fs::path& p) {
  // .obs, or RINEX 2 style .yyO / .yyo
  const std::string ext = p.extension().string();
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  return ext == ".obs" ||
         (ext.size() == 4 && digit(ext[1]) && digit(ext[2]) && (ext[3] == 'o' || ext[3] == 'O'));
}

TEST(RinexObsReal, ReadsEachFileAsExpected) {
  const auto root = data();
  if (!root) GTEST_SKIP() << "skipped: data not found";
  for (const Expected& x : table()) {
    SCOPED_TRACE(x.path);
    const fs::path path = *root / x.path;
    if (!fs::exists(path)) GTEST_SKIP() << "skipped: data not found: " << path;
    Diagnostics diag;
    const ObsData d = readRinexObs(path.string(), diag);
    EXPECT_EQ(diag.count(), 0u);
    for (const auto& w : diag.warnings()) ADD_FAILURE() << w.toString();
    ASSERT_EQ(d.epochs.size(), x.epochs);
    EXPECT_EQ(d.epochs.front().time, GpsTime::fromCalendar(x.first)) << d.epochs.front().time.toString(7);
    EXPECT_EQ(d.epochs.back().time, GpsTime::fromCalendar(x.last)) << d.epochs.back().time.toString(7);
    for (std::size_t i = 1; i < d.epochs.size(); ++i) ASSERT_LT(d.epochs[i - 1].time, d.epochs[i].time);
    const ObsEpoch& e = d.epochs.front();
    ASSERT_EQ(e.sats.size(), x.first_sats);
    EXPECT_EQ(e.sats.front().sat, x.sat);
    const SignalObs* s = e.sats.front().find(x.band, x.attr);
    ASSERT_NE(s, nullptr);
    EXPECT_DOUBLE_EQ(s->code_m, x.code_m);
    EXPECT_DOUBLE_EQ(s->phase_cyc, x.phase_cyc);
    EXPECT_EQ(s->ssi, x.ssi);
    EXPECT_TRUE(d.header.approx_pos.isApprox(x.approx_pos, 1e-12));
    ASSERT_TRUE(d.header.obs_types.count(x.sys));
    EXPECT_EQ(d.header.obs_types.at(x.sys), x.types);
  }
}

TEST(RinexObsReal, SpotValues) {
  const auto root = data();
  if (!root) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  {
    // 07590920.05o, first epoch, G03: L2 43647388.242 with LLI 4 (anti-spoofing), P2 24767684.822.
    const fs::path p = *root / "gnss/rtklib_geonet_0759_3040_2005/07590920.05o";
    if (!fs::exists(p)) GTEST_SKIP() << "skipped: data not found";
    const ObsData d = readRinexObs(p.string(), diag);
    const SignalObs* l2 = d.epochs[0].sats[0].find('2', 'W');
    ASSERT_NE(l2, nullptr);
    EXPECT_DOUBLE_EQ(l2->phase_cyc, 43647388.242);
    EXPECT_DOUBLE_EQ(l2->code_m, 24767684.822);
    EXPECT_EQ(l2->lli, 4);
    EXPECT_DOUBLE_EQ(d.header.interval_s, 30.0);
  }
  {
    // Septentrio rover: R17 in the first epoch, GLONASS slots and the leap seconds.
    const fs::path p = *root / "gnss/matrtklib_static_septentrio_2024/rover.obs";
    const ObsData d = readRinexObs(p.string(), diag);
    const SatObs* r17 = d.epochs[0].find({System::GLO, 17});
    ASSERT_NE(r17, nullptr);
    const SignalObs* l2 = r17->find('2', 'C');
    ASSERT_NE(l2, nullptr);
    EXPECT_DOUBLE_EQ(l2->code_m, 20112228.883);
    EXPECT_DOUBLE_EQ(l2->phase_cyc, 83708018.268);
    EXPECT_DOUBLE_EQ(l2->doppler_hz, -443.548);
    EXPECT_DOUBLE_EQ(l2->cn0_dbhz, 48.406);
    EXPECT_EQ(l2->ssi, 8);
    EXPECT_EQ(d.header.glonass_slots.at(2), -4);
    EXPECT_EQ(d.header.glonass_slots.size(), 8u);
    EXPECT_EQ(d.header.leap_seconds, 18);
    EXPECT_DOUBLE_EQ(d.header.phase_shifts.at({'G', "L2L"}), 0.0);
  }
  {
    // Septentrio base: GLONASS SLOT / FRQ # continues on a second line.
    const fs::path p = *root / "gnss/matrtklib_static_septentrio_2024/base.obs";
    const ObsData d = readRinexObs(p.string(), diag);
    EXPECT_EQ(d.header.glonass_slots.size(), 9u);
    EXPECT_EQ(d.header.glonass_slots.at(24), 2);
    EXPECT_EQ(d.header.glonass_slots.at(18), -3);
  }
  {
    // UrbanNav: G19 in the first epoch has a blank phase carrying only LLI 3.
    const fs::path p = *root / "gnss/urbannav_hk_tst_20190428_rover_only/COM3_190428_124409.obs";
    const ObsData d = readRinexObs(p.string(), diag);
    const SignalObs* l1 = d.epochs[0].find({System::GPS, 19})->find('1', 'C');
    EXPECT_TRUE(std::isnan(l1->phase_cyc));
    EXPECT_EQ(l1->lli, 3);
    EXPECT_DOUBLE_EQ(l1->doppler_hz, -964.165);
  }
  EXPECT_EQ(diag.count(), 0u);
}

// Every observation file under gnss/ and imu/ is in the table, so a new data set is not
// silently left untested.
TEST(RinexObsReal, TableCoversEveryObsFile) {
  const auto root = data();
  if (!root) GTEST_SKIP() << "skipped: data not found";
  for (const char* sub : {"gnss", "imu"}) {
    if (!fs::is_directory(*root / sub)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(*root / sub)) {
      if (!entry.is_regular_file() || !isObsFile(entry.path())) continue;
      const std::string rel = fs::relative(entry.path(), *root).generic_string();
      const bool listed =
          std::any_of(table().begin(), table().end(), [&](const Expected& x) { return x.path == rel; });
      EXPECT_TRUE(listed) << rel << " is not in the table of test_rinex_obs_data.cpp";
    }
  }
}

}  // namespace
}  // namespace canyon::gnss
