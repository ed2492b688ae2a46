// The code innovation gate against a predicted position (estimator/innovation_gate.h).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "estimator/dd_factors.h"
#include "estimator/innovation_gate.h"

using namespace canyon;
using namespace canyon::estimator;

namespace {

const Eigen::Vector3d kRover(-2417534.8, 5386366.8, 2405058.8);
const Eigen::Vector3d kBase = kRover + Eigen::Vector3d(700.0, -500.0, 300.0);

// One GPS L1 group: eight satellites around the sky, SD code = SD range + clock (+ excess).
gnss::SdEpoch epoch(const std::vector<double>& excess_m, double clock_m) {
  gnss::SdEpoch sd;
  const Eigen::Vector3d up = kRover.normalized();
  const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized();
  const Eigen::Vector3d north = up.cross(east);
  for (std::size_t i = 0; i < excess_m.size(); ++i) {
    const double az = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(excess_m.size());
    const double el = 0.3 + 0.12 * static_cast<double>(i % 4);
    const Eigen::Vector3d u = std::cos(el) * (std::cos(az) * north + std::sin(az) * east) + std::sin(el) * up;
    gnss::SignalSd x;
    x.sat = gnss::SatId{gnss::System::GPS, static_cast<uint8_t>(i + 1)};
    x.band = '1';
    x.sat_pos_rover = kRover + 2.2e7 * u;
    x.base_range_m = sagnacRange(x.sat_pos_rover, kBase);
    x.code_m = sagnacRange(x.sat_pos_rover, kRover) - x.base_range_m + clock_m + excess_m[i];
    sd.signals.push_back(x);
  }
  return sd;
}

auto constantSigma(double s) {
  return [s](const gnss::SignalSd&) { return s; };
}

}  // namespace

// Two NLOS satellites, 12 m and 25 m of extra path, among eight: both are gated, whatever the
// receiver clock; the LOS ones are kept.
TEST(InnovationGate, FlagsNlosDelaysAgainstAGoodPrediction) {
  const gnss::SdEpoch sd = epoch({0, 0, 12.0, 0, 0, 25.0, 0, 0}, 3.7e4);
  const auto out = codeInnovationOutliers(sd, kRover + Eigen::Vector3d(0.3, -0.2, 0.1), constantSigma(0.6), 1.0, 4.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.count(gnss::SatId{gnss::System::GPS, 3}));
  EXPECT_TRUE(out.count(gnss::SatId{gnss::System::GPS, 6}));
}

// Noise-level errors stay in.
TEST(InnovationGate, KeepsCleanCode) {
  const gnss::SdEpoch sd = epoch({0.4, -0.5, 0.2, 0.9, -0.8, 0.1, 0.3, -0.2}, -120.0);
  EXPECT_TRUE(codeInnovationOutliers(sd, kRover, constantSigma(0.6), 1.0, 4.0).empty());
}

// A prediction 60 m off makes most satellites disagree: then the prediction, not the code, is
// suspect, and the group is left alone rather than stripped of its good satellites.
TEST(InnovationGate, LeavesAGroupAloneWhenMostDisagree) {
  const gnss::SdEpoch sd = epoch({0, 0, 0, 0, 0, 0, 0, 0}, 0.0);
  const Eigen::Vector3d far = kRover + 60.0 * kRover.normalized().cross(Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_TRUE(codeInnovationOutliers(sd, far, constantSigma(0.6), 1.0, 4.0).empty());
}
