// Every navigation file of the shared data set reads without a single warning, with the record
// counts per system that the files hold (counted independently with grep on the record lines).
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "common/data_paths.h"
#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

struct Expected {
  const char* path;  ///< relative to the data root
  int gps, glo, gal, bds, qzs, skipped;
  int leap;
  bool gps_iono, bds_iono;
};

// Record-start lines after END OF HEADER, counted with grep -E '^[GRECJ][ 0-9][0-9] [0-9]{4}'
// (RINEX 3) or '^[ 0-9][0-9] [ 0-9][0-9] ' (RINEX 2).
constexpr std::array<Expected, 6> kFiles{{
    {"gnss/rtklib_geonet_0759_3040_2005/07590920.05n", 162, 0, 0, 0, 0, 0, 13, true, false},
    {"gnss/rtklib_geonet_0759_3040_2005/30400920.05n", 164, 0, 0, 0, 0, 0, 13, true, false},
    {"gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19n", 203, 0, 0, 0, 0, 0, 18, true, false},
    {"gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19b", 0, 0, 0, 356, 0, 0, 18, false, true},
    {"gnss/matrtklib_static_septentrio_2024/base.nav", 13, 19, 67, 32, 3, 0, 18, true, false},
    {"imu/instinct_vn310_reachm2_static_20230629/reach-m2-01_raw_202306291111.nav", 11, 10, 15, 8,
     0, 0, 18, true, false},
}};

int count(const NavData& nav, System s) {
  int n = 0;
  for (const auto& e : nav.kepler) n += e.sat.sys == s;
  return n;
}

TEST(RinexNavReal, EveryFileReadsWithoutWarnings) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  int found = 0;
  for (const auto& f : kFiles) {
    const auto path = *root / f.path;
    if (!std::filesystem::exists(path)) continue;
    ++found;
    SCOPED_TRACE(f.path);
    Diagnostics diag;
    const NavData nav = readRinexNav(path.string(), diag);
    for (const auto& w : diag.warnings()) ADD_FAILURE() << w.toString();
    EXPECT_EQ(diag.count(), 0u);
    EXPECT_EQ(count(nav, System::GPS), f.gps);
    EXPECT_EQ(static_cast<int>(nav.glonass.size()), f.glo);
    EXPECT_EQ(count(nav, System::GAL), f.gal);
    EXPECT_EQ(count(nav, System::BDS), f.bds);
    EXPECT_EQ(count(nav, System::QZS), f.qzs);
    EXPECT_EQ(static_cast<int>(nav.skipped_records), f.skipped);
    EXPECT_EQ(nav.leap_seconds, f.leap);
    EXPECT_EQ(nav.gps_iono.valid, f.gps_iono);
    EXPECT_EQ(nav.bds_iono.valid, f.bds_iono);
  }
  if (found == 0) GTEST_SKIP() << "skipped: data not found";
}

// No navigation file under the data root is left out of the table above.
TEST(RinexNavReal, TableCoversEveryNavFile) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  for (const char* sub : {"gnss", "imu"}) {
    std::error_code ec;
    if (!std::filesystem::is_directory(*root / sub, ec)) continue;
    for (const auto& de : std::filesystem::recursive_directory_iterator(*root / sub, ec)) {
      const std::string ext = de.path().extension().string();
      // .nav, RINEX 2 .yyn/.yyg, BeiDou .yyb
      const bool nav_ext = ext == ".nav" || (ext.size() == 4 && std::isdigit(static_cast<unsigned char>(ext[1])) &&
                                             std::isdigit(static_cast<unsigned char>(ext[2])) &&
                                             (ext[3] == 'n' || ext[3] == 'g' || ext[3] == 'b'));
      if (!nav_ext) continue;
      const std::string rel = std::filesystem::relative(de.path(), *root).string();
      bool listed = false;
      for (const auto& f : kFiles) listed = listed || rel == f.path;
      EXPECT_TRUE(listed) << rel << " is not in the expected-count table";
      Diagnostics diag;
      EXPECT_NO_THROW(readRinexNav(de.path().string(), diag)) << rel;
      EXPECT_EQ(diag.count(), 0u) << rel;
    }
  }
}

}  // namespace
}  // namespace canyon::gnss
