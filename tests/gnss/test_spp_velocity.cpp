// Doppler velocity and clock drift on synthetic range rates.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gnss/spp_velocity.h"
#include "spp_synthetic.h"

using namespace canyon;
using namespace canyon::gnss;
using namespace canyon::gnss::testing;

namespace {

std::vector<RangeRateMeasurement> makeRates(const Eigen::Vector3d& rx, const Eigen::Vector3d& vr,
                                            double drift_mps, std::mt19937& rng,
                                            double sigma = 0.0) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> uv(-3000.0, 3000.0), ud(-1e-10, 1e-10);
  std::vector<RangeRateMeasurement> out;
  for (const auto& s : eightGps()) {
    RangeRateMeasurement m;
    m.sat = s.sat;
    m.sat_pos = satelliteAt(rx, s.az_deg, s.el_deg);
    m.sat_vel = Eigen::Vector3d(uv(rng), uv(rng), uv(rng));
    m.sat_clock_drift = ud(rng);
    m.range_rate_mps = geometricRangeRate(m.sat_pos, m.sat_vel, rx, vr) + drift_mps -
                       kSpeedOfLight * m.sat_clock_drift + sigma * n01(rng);
    m.variance = sigma > 0 ? sigma * sigma : 0.01;
    out.push_back(m);
  }
  return out;
}

}  // namespace

TEST(SppVelocity, ExactRecoveryFromSyntheticDoppler) {
  std::mt19937 rng(1);
  const Eigen::Vector3d rx = receiverEcef(), vr(12.5, -3.25, 0.75);
  const auto meas = makeRates(rx, vr, 87.0, rng);
  const VelocityResult r = solveVelocity(meas, rx, VelocityOptions{});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.vel - vr).norm(), 1e-7);
  EXPECT_NEAR(r.clock_drift_mps, 87.0, 1e-7);
  EXPECT_EQ(r.num_used, 8);
  EXPECT_TRUE(r.consistent);
}

TEST(SppVelocity, DopplerSignConvention) {
  // A receiver moving towards a satellite at zenith sees a positive Doppler (range decreasing).
  const Eigen::Vector3d rx = receiverEcef();
  const Eigen::Vector3d s = satelliteAt(rx, 0, 90);
  const Eigen::Vector3d up = (s - rx).normalized();
  const double lambda = kSpeedOfLight / 1575.42e6;
  const double rate = geometricRangeRate(s, Eigen::Vector3d::Zero(), rx, 10.0 * up);
  const double doppler_hz = -rate / lambda;
  EXPECT_GT(doppler_hz, 0.0);
  EXPECT_NEAR(rate, -10.0, 1e-2);
}

TEST(SppVelocity, NoisyWithinSigmaAndFaultExcluded) {
  std::mt19937 rng(9);
  const Eigen::Vector3d rx = receiverEcef(), vr(-20.0, 4.0, 1.0);
  auto meas = makeRates(rx, vr, -15.0, rng, 0.05);
  meas[3].range_rate_mps += 3.0;
  const VelocityResult r = solveVelocity(meas, rx, VelocityOptions{});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_FALSE(r.used[3]);
  EXPECT_EQ(r.num_used, 7);
  EXPECT_LT((r.vel - vr).norm(), 0.3);
  VelocityOptions no_fde;
  no_fde.fde = false;
  const VelocityResult plain = solveVelocity(meas, rx, no_fde);
  EXPECT_GT((plain.vel - vr).norm(), (r.vel - vr).norm());
}

TEST(SppVelocity, TooFewMeasurements) {
  std::mt19937 rng(2);
  const Eigen::Vector3d rx = receiverEcef();
  auto meas = makeRates(rx, Eigen::Vector3d::Zero(), 0.0, rng);
  meas.resize(3);
  const VelocityResult r = solveVelocity(meas, rx, VelocityOptions{});
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("too few"), std::string::npos);
}
