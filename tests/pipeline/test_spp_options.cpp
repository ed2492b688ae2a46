#include <gtest/gtest.h>

#include "pipeline/run_spp.h"

using namespace canyon;

TEST(RunSpp, OptionsFollowTheConfiguration) {
  pipeline::SolveConfig cfg;
  cfg.elevation_mask_deg = 17.0;
  cfg.systems = {"G", "C"};
  const gnss::SppOptions o = pipeline::sppOptionsFor(cfg);
  EXPECT_DOUBLE_EQ(o.elevation_mask_deg, 17.0);
  EXPECT_EQ(o.systems_mask, (1u << gnss::systemIndex(gnss::System::GPS)) | (1u << gnss::systemIndex(gnss::System::BDS)));
}
