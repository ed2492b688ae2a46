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

// The same sky seen by a rover moving at v (ECEF): each satellite's Doppler (L1, Hz) is its range
// rate u^T (v - v_s) plus the receiver clock drift (m/s) and an extra rate (a moving reflection).
gnss::SdEpoch dopplerEpoch(const Eigen::Vector3d& v, const std::vector<double>& excess_rate_mps, double drift_mps) {
  gnss::SdEpoch sd = epoch(std::vector<double>(excess_rate_mps.size(), 0.0), 0.0);
  for (std::size_t i = 0; i < sd.signals.size(); ++i) {
    gnss::SignalSd& x = sd.signals[i];
    x.wavelength_m = 299792458.0 / 1575.42e6;
    x.sat_vel = Eigen::Vector3d(-1500.0, 2000.0, 800.0 * static_cast<double>(i % 3));
    x.sat_clock_drift_mps = 0.2 * static_cast<double>(i);
    const Eigen::Vector3d u = (x.sat_pos_rover - kRover).normalized();
    const double range_rate = u.dot(x.sat_vel - v) + drift_mps - x.sat_clock_drift_mps + excess_rate_mps[i];
    x.rover_doppler_hz = -range_rate / x.wavelength_m;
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

// A rover at 10 m/s: two reflections off walls across its path change their length at 1.5 and
// -0.8 m/s; with the velocity predicted to 3 cm/s both are gated, whatever the clock drift.
TEST(DopplerGate, FlagsMovingReflectionsAgainstAGoodVelocity) {
  const Eigen::Vector3d v(6.0, -8.0, 0.0);
  const gnss::SdEpoch sd = dopplerEpoch(v, {0, 1.5, 0, 0, 0, 0, -0.8, 0}, 140.0);
  const auto out = dopplerInnovationOutliers(sd, kRover, v + Eigen::Vector3d(0.02, 0.02, -0.01), constantSigma(0.1),
                                             0.05, 4.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.count(gnss::SatId{gnss::System::GPS, 2}));
  EXPECT_TRUE(out.count(gnss::SatId{gnss::System::GPS, 7}));
}

// Noise-level range rates stay in, and a signal without Doppler is never flagged.
TEST(DopplerGate, KeepsCleanDopplerAndIgnoresMissingOnes) {
  const Eigen::Vector3d v(6.0, -8.0, 0.0);
  gnss::SdEpoch sd = dopplerEpoch(v, {0.05, -0.08, 0.02, 0.1, -0.04, 0.0, 0.07, -0.1}, -20.0);
  sd.signals[3].rover_doppler_hz = std::nan("");
  EXPECT_TRUE(dopplerInnovationOutliers(sd, kRover, v, constantSigma(0.1), 0.05, 4.0).empty());
}

// A predicted velocity 2 m/s off (a wrong heading) makes most satellites disagree: nothing is
// gated. Fewer than four satellites with Doppler give no median worth the name.
TEST(DopplerGate, LeavesTheEpochAloneWhenThePredictionIsSuspect) {
  const Eigen::Vector3d v(6.0, -8.0, 0.0);
  const gnss::SdEpoch sd = dopplerEpoch(v, std::vector<double>(8, 0.0), 0.0);
  EXPECT_TRUE(dopplerInnovationOutliers(sd, kRover, v + Eigen::Vector3d(1.6, 1.2, 0.0), constantSigma(0.1), 0.05, 4.0)
                  .empty());
  const gnss::SdEpoch few = dopplerEpoch(v, {0, 3.0, 0}, 0.0);
  EXPECT_TRUE(dopplerInnovationOutliers(few, kRover, v, constantSigma(0.1), 0.05, 4.0).empty());
}
