#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "vision/kitti_calib.h"

using namespace canyon;
using namespace canyon::vision;

TEST(KittiCalib, ReadsSequence00) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  const auto k = readKittiCalibration((*root / "camera/kitti_odometry00/calib.txt").string(), 1241, 376);
  EXPECT_DOUBLE_EQ(k.left.fx, 718.856);
  EXPECT_DOUBLE_EQ(k.left.cx, 607.1928);
  EXPECT_DOUBLE_EQ(k.left.cy, 185.2157);
  EXPECT_NEAR(k.baseline_m, 0.5372, 1e-4);
  EXPECT_NEAR(k.right.T_b_c.translation().x(), k.baseline_m, 1e-12);
  EXPECT_EQ(k.right.width, 1241);
}

TEST(KittiCalib, ErrorsNameFileAndLine) {
  const std::string p0 = "P0: 700 0 600 0 0 700 180 0 0 0 1 0\n";
  try {
    parseKittiCalibration(p0, "calib.txt", 10, 10);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing P1"), std::string::npos);
  }
  try {
    parseKittiCalibration(p0 + "P1: 700 0 600 -380 0 700 180\n", "calib.txt", 10, 10);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
  }
  EXPECT_THROW(parseKittiCalibration(p0 + "P1: 700 0 600 380 0 700 180 0 0 0 1 0\n", "c", 10, 10), InputError);
  EXPECT_THROW(parseKittiCalibration(p0 + "garbage\n", "c", 10, 10), InputError);
  EXPECT_THROW(readKittiCalibration("/nonexistent/calib.txt", 10, 10), InputError);
}
