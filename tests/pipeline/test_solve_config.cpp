#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/diagnostics.h"
#include "pipeline/solve_config.h"

using namespace canyon;
using namespace canyon::pipeline;
using canyon::config::Registry;

TEST(Registry, SetsTypedFieldsAndRejectsUnknownKeys) {
  SolveConfig cfg;
  Registry r;
  cfg.bind(r);
  r.setAssignment("gnss.elevation_mask_deg=15");
  r.set("spp.raim_fde", "false");
  r.set("gnss.systems", "G,E");
  EXPECT_DOUBLE_EQ(cfg.elevation_mask_deg, 15.0);
  EXPECT_FALSE(cfg.spp.raim_fde);
  ASSERT_EQ(cfg.systems.size(), 2u);
  EXPECT_EQ(cfg.systemsMask(), 0b101u);
  EXPECT_THROW(r.set("gnss.no_such_key", "1"), UsageError);
  EXPECT_THROW(r.set("gnss.elevation_mask_deg", "ten"), UsageError);
  EXPECT_THROW(r.set("mode", "ppp"), UsageError);
  EXPECT_THROW(r.setAssignment("novalue"), UsageError);
}

TEST(Registry, YamlNestedKeysAndErrors) {
  SolveConfig cfg;
  Registry r;
  cfg.bind(r);
  r.applyYamlString("gnss:\n  elevation_mask_deg: 20\n  systems: [G, C]\nspp:\n  sigma_code_m: 0.5\n", "t.yaml");
  EXPECT_DOUBLE_EQ(cfg.elevation_mask_deg, 20.0);
  EXPECT_DOUBLE_EQ(cfg.spp.sigma_code_m, 0.5);
  EXPECT_EQ(cfg.systemsMask(), (1u << 0) | (1u << 3));
  try {
    r.applyYamlString("gnss:\n  typo_key: 1\n", "bad.yaml");
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("typo_key"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
  }
  EXPECT_THROW(r.applyYamlString("gnss: [unclosed\n", "broken.yaml"), InputError);
}

TEST(Registry, DumpIsCompleteAndReadsBack) {
  SolveConfig cfg;
  Registry r;
  cfg.bind(r);
  cfg.elevation_mask_deg = 12.5;
  cfg.systems = {"G", "R"};
  const std::string text = r.dump();
  for (const auto& e : r.entries()) EXPECT_NE(text.find(e.key.substr(e.key.find('.') + 1) + ":"), std::string::npos) << e.key;
  EXPECT_NE(text.find("[deg]"), std::string::npos);
  SolveConfig back;
  Registry rb;
  back.bind(rb);
  rb.applyYamlString(text, "dump");
  EXPECT_DOUBLE_EQ(back.elevation_mask_deg, 12.5);
  EXPECT_EQ(back.systems, cfg.systems);
  EXPECT_EQ(rb.dump(), text);
}

TEST(SolveConfig, ValidateNamesTheKey) {
  SolveConfig cfg;
  cfg.elevation_mask_deg = 95;
  try {
    cfg.validate();
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("gnss.elevation_mask_deg"), std::string::npos);
  }
  cfg.elevation_mask_deg = 10;
  cfg.systems = {"X"};
  EXPECT_THROW(cfg.validate(), UsageError);
}

TEST(SolveConfig, Cn0WeightingKeysAreChecked) {
  const auto names = [](void (*spoil)(SolveConfig&)) {
    SolveConfig cfg;
    spoil(cfg);
    try {
      cfg.validate();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_slope_db = 0.0; }).find("rtk.cn0_slope_db"), std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_tolerance_db = -1.0; }).find("rtk.cn0_tolerance_db"),
            std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_template.quantile = 1.0; }).find("rtk.cn0_quantile"),
            std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_template.rolloff_db = std::nan(""); }).find("rtk.cn0_rolloff_db"),
            std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_phase_slope_db = -1.0; }).find("rtk.cn0_phase_slope_db"),
            std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.stochastic.cn0_phase_tolerance_db = -1.0; })
                .find("rtk.cn0_phase_tolerance_db"),
            std::string::npos);
  EXPECT_NE(names([](SolveConfig& c) { c.rtk.inertial_cn0_slope_db = std::nan(""); }).find("rtk.inertial_cn0_slope_db"),
            std::string::npos);
  SolveConfig fine;
  fine.validate();
}

TEST(Presets, EachPresetAppliesAndUnknownIsRefused) {
  for (const auto& name : presetNames()) {
    SolveConfig cfg;
    Registry r;
    cfg.bind(r);
    for (const auto& a : presetAssignments(name)) r.setAssignment(a);
    cfg.validate();
  }
  SolveConfig ped, veh;
  Registry rp, rv;
  ped.bind(rp);
  veh.bind(rv);
  for (const auto& a : presetAssignments("pedestrian")) rp.setAssignment(a);
  for (const auto& a : presetAssignments("vehicle")) rv.setAssignment(a);
  EXPECT_LT(ped.max_speed_mps, veh.max_speed_mps);
  EXPECT_THROW(presetAssignments("boat"), UsageError);
}
