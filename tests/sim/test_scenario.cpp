#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/diagnostics.h"
#include "sim/scenario.h"
#include "sim/scenario_yaml.h"

using namespace canyon;
using namespace canyon::sim;

namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, BuiltinsAreValidAndRoundTrip) {
  for (const auto& name : builtinScenarioNames()) {
    const Scenario s = scenarioByName(name);
    EXPECT_EQ(s.validate(), "") << name;
    EXPECT_EQ(s.name, name);
    const std::string text = formatScenario(s);
    const Scenario r = parseScenario(text, name);
    EXPECT_EQ(formatScenario(r), text) << name;
  }
  EXPECT_THROW(scenarioByName("nowhere"), UsageError);
  EXPECT_THROW(resolveScenario("urban-canyn"), UsageError);
  EXPECT_THROW(resolveScenario("/no/such/file.yaml"), InputError);
  EXPECT_EQ(resolveScenario("tunnel").name, "tunnel");
}

TEST(Scenario, RoundTripKeepsEveryValue) {
  Scenario s = scenarioByName("tunnel");
  s.duration_s = 123.456789012345;
  s.start_time = {2023, 2, 3, 4, 5, 6.25};
  s.city.buildings.push_back({10.5, -20.25, 12, 8, 44.5, 30});
  s.gnss.systems = {"G", "E"};
  s.camera.distortion = {-0.1, 0.01, 1e-5, -2e-6, 0.001};
  s.imu.gyro_noise_density = 1.0 / 3.0;
  s.gnss.antenna_lever_arm_b = {0.1, -0.2, 1.0 / 7.0};
  const Scenario r = parseScenario(formatScenario(s), "mem");
  EXPECT_EQ(r.duration_s, s.duration_s);
  EXPECT_EQ(r.start_time.second, 6.25);
  EXPECT_EQ(r.start_time.minute, 5);
  ASSERT_EQ(r.city.buildings.size(), 1u);
  EXPECT_EQ(r.city.buildings[0].n_m, -20.25);
  EXPECT_EQ(r.gnss.systems, s.gnss.systems);
  EXPECT_EQ(r.camera.distortion, s.camera.distortion);
  EXPECT_EQ(r.imu.gyro_noise_density, s.imu.gyro_noise_density);
  EXPECT_EQ(r.gnss.antenna_lever_arm_b, s.gnss.antenna_lever_arm_b);
  EXPECT_EQ(r.trajectory.waypoints.size(), s.trajectory.waypoints.size());
  EXPECT_EQ(r.trajectory.waypoints.back().e_m, s.trajectory.waypoints.back().e_m);
  EXPECT_TRUE(r.trajectory.tunnel.enabled);
  ASSERT_EQ(r.city.streets.size(), 1u);
  EXPECT_EQ(r.city.streets[0].width_m, s.city.streets[0].width_m);
  EXPECT_EQ(formatScenario(r), formatScenario(s));
}

// The urban canyon holds a narrow street between towers; the suburb of open-sky does not, and
// its receiver has the clear-sky error budget (docs/simulator.md).
TEST(Scenario, CanyonStreetAndOpenSkyBudget) {
  const Scenario u = scenarioByName("urban-canyon"), o = scenarioByName("open-sky");
  ASSERT_EQ(u.city.streets.size(), 1u);
  EXPECT_EQ(u.city.streets[0].axis, "ns");
  EXPECT_EQ(u.city.streets[0].offset, 0);
  // A deep canyon (height over width above 3), still wide enough for a lane each way and a
  // parking lane beside it (3.5 m + 2.2 m per half road), so that parked cars line it.
  EXPECT_GT(u.city.streets[0].height_min_m / u.city.streets[0].width_m, 3.0);
  EXPECT_GE(0.5 * (u.city.streets[0].width_m - 2.0 * u.city.sidewalk_m), 3.5 + 2.2);
  EXPECT_TRUE(o.city.streets.empty());
  EXPECT_LT(o.gnss.thermal_noise.carrier_sigma_m, u.gnss.thermal_noise.carrier_sigma_m);
  EXPECT_LT(o.gnss.cycle_slips.rate_per_min, u.gnss.cycle_slips.rate_per_min);
  EXPECT_LT(o.gnss.thermal_noise.fading_db, u.gnss.thermal_noise.fading_db);
  // Roofs below 11 deg from the near lane: (height_max - antenna) / (half street - lane + setback).
  const double near_m = 0.5 * o.city.street_width_min_m - o.trajectory.lane_offset_m + o.city.setback_m;
  const double antenna_m = o.trajectory.body_height_m + o.gnss.antenna_lever_arm_b.z();
  EXPECT_LT(std::atan2(o.city.height_max_m - antenna_m, near_m) * 180.0 / 3.14159265358979323846, 11.0);

  EXPECT_NE(errorOf("city:\n  streets:\n    - {axis: up}\n").find("city.streets[0].axis"), std::string::npos);
  EXPECT_NE(errorOf("city:\n  streets:\n    - {offset: 9}\n").find("city.streets[0].offset"), std::string::npos);
  EXPECT_NE(errorOf("city:\n  streets:\n    - {width_m: 8}\n").find("city.streets[0].width_m"), std::string::npos);
  EXPECT_TRUE(parseScenario("city:\n  streets: []\n", "s.yaml").city.streets.empty());
}

TEST(Scenario, PartialFileKeepsDefaultsAndBase) {
  const Scenario s = parseScenario("duration_s: 60\ncity:\n  seed: 99\n", "p.yaml");
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.city.seed, 99u);
  EXPECT_EQ(s.city.streets_ns, Scenario{}.city.streets_ns);
  const Scenario o = parseScenario("base: open-sky\nduration_s: 30\n", "b.yaml");
  EXPECT_EQ(o.name, "open-sky");
  EXPECT_EQ(o.city.height_max_m, scenarioByName("open-sky").city.height_max_m);
  EXPECT_EQ(parseScenario("", "empty.yaml").name, "urban-canyon");
}

TEST(Scenario, ImuGradeSetsMagnitudesAndKeysOverride) {
  ImuSpec mems;
  ASSERT_TRUE(applyImuGrade(mems, "mems"));
  EXPECT_EQ(formatScenario(Scenario{}), [&] {
    Scenario s;
    s.imu = mems;
    return formatScenario(s);
  }()) << "the defaults are the mems grade";
  EXPECT_FALSE(applyImuGrade(mems, "navigation"));
  const Scenario t = parseScenario("imu:\n  grade: tactical\n", "g.yaml");
  EXPECT_LT(t.imu.gyro_noise_density, Scenario{}.imu.gyro_noise_density / 5);
  const Scenario o = parseScenario("imu:\n  grade: tactical\n  accel_noise_density: 0.5\n", "g.yaml");
  EXPECT_EQ(o.imu.accel_noise_density, 0.5);
  EXPECT_EQ(o.imu.gyro_noise_density, t.imu.gyro_noise_density);
}

TEST(Scenario, ErrorsNameTheKey) {
  EXPECT_NE(errorOf("city:\n  seeed: 1\n").find("unknown key 'city.seeed'"), std::string::npos);
  EXPECT_NE(errorOf("bogus: 1\n").find("unknown key 'bogus'"), std::string::npos);
  EXPECT_NE(errorOf("gnss:\n  nlos:\n    enabld: true\n").find("'gnss.nlos.enabld'"), std::string::npos);
  EXPECT_NE(errorOf("trajectory:\n  waypoints:\n    - {e_m: 1, n_m: 2, stop: 3}\n").find("trajectory.waypoints[0].stop"),
            std::string::npos);
  EXPECT_NE(errorOf("duration_s: abc\n").find("'duration_s' must be a number"), std::string::npos);
  EXPECT_NE(errorOf("duration_s: -5\n").find("duration_s"), std::string::npos);
  EXPECT_NE(errorOf("city: 5\n").find("'city' must be a map"), std::string::npos);
  EXPECT_NE(errorOf("imu:\n  grade: navigation\n").find("imu.grade"), std::string::npos);
  EXPECT_NE(errorOf("camera:\n  distortion: [1, 2]\n").find("camera.distortion"), std::string::npos);
  EXPECT_NE(errorOf("start_time: \"2024-13-01 00:00:00\"\n").find("start_time"), std::string::npos);
  EXPECT_NE(errorOf("city:\n  street_width_min_m: 30\n  street_width_max_m: 20\n").find("city.street_width_max_m"),
            std::string::npos);
  EXPECT_NE(errorOf("a: [1\n").find("YAML"), std::string::npos);
  EXPECT_NE(errorOf("base: mars\n").find("base"), std::string::npos);
  // The line of the offending key is reported.
  EXPECT_NE(errorOf("duration_s: 10\ncity:\n  seeed: 1\n").find("s.yaml:3:"), std::string::npos);
}

TEST(Scenario, KeyTableListsEveryKey) {
  const std::string t = scenarioKeyTable();
  EXPECT_NE(t.find("`gnss.cycle_slips.rate_per_min`"), std::string::npos);
  EXPECT_NE(t.find("`trajectory.waypoints[].stop_s`"), std::string::npos);
  EXPECT_NE(t.find("`camera.p_b_c0`"), std::string::npos);
}
