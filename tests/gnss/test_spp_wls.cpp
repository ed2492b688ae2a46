// SPP core: weighted least squares, DOPs, chi-square, RAIM FDE and robust re-weighting on
// synthetic satellites (no ephemerides involved).
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "gnss/ambiguity_resolution.h"
#include "gnss/spp_wls.h"
#include "spp_synthetic.h"

using namespace canyon;
using namespace canyon::gnss;
using namespace canyon::gnss::testing;

namespace {

std::array<double, kNumSystems> clocks(double gps, double bds = 0.0) {
  std::array<double, kNumSystems> c{};
  c[static_cast<size_t>(systemIndex(System::GPS))] = gps;
  c[static_cast<size_t>(systemIndex(System::BDS))] = bds;
  return c;
}

WlsOptions plainOptions() {
  WlsOptions o;
  o.raim_fde = false;
  o.robust = false;
  return o;
}

}  // namespace

TEST(SppWls, ExactRecoveryFromEarthCentreNoiseless) {
  const Eigen::Vector3d rx = receiverEcef();
  const auto meas = makeRanges(eightGps(), rx, clocks(12345.678));
  const WlsResult r = solveWls(meas, plainOptions());
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.pos - rx).norm(), 1e-4);
  EXPECT_NEAR(r.clock_m[0], 12345.678, 1e-4);
  EXPECT_TRUE(r.clock_valid[0]);
  EXPECT_FALSE(r.clock_valid[static_cast<size_t>(systemIndex(System::BDS))]);
  EXPECT_EQ(r.num_used, 8);
  EXPECT_EQ(r.dof, 4);
  EXPECT_LT(r.chi2, 1e-6);
  EXPECT_TRUE(r.consistent);
  for (double v : r.residual_m) EXPECT_LT(std::abs(v), 1e-4);
}

TEST(SppWls, InterSystemClockPerSystem) {
  const Eigen::Vector3d rx = receiverEcef();
  auto sats = eightGps();
  sats.resize(5);
  sats.push_back({{System::BDS, 7}, 60, 50});
  sats.push_back({{System::BDS, 9}, 180, 30});
  sats.push_back({{System::BDS, 12}, 280, 70});
  const auto meas = makeRanges(sats, rx, clocks(-3000.0, -2950.5));
  const WlsResult r = solveWls(meas, plainOptions(), rx + Eigen::Vector3d(500, -300, 200));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.pos - rx).norm(), 1e-4);
  EXPECT_NEAR(r.clock_m[static_cast<size_t>(systemIndex(System::GPS))], -3000.0, 1e-4);
  EXPECT_NEAR(r.clock_m[static_cast<size_t>(systemIndex(System::BDS))], -2950.5, 1e-4);
  EXPECT_EQ(r.dof, 8 - 5);
}

TEST(SppWls, TooFewSatellitesIsInvalidWithReason) {
  const Eigen::Vector3d rx = receiverEcef();
  auto sats = eightGps();
  sats.resize(3);
  const WlsResult r = solveWls(makeRanges(sats, rx, clocks(0.0)), plainOptions());
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("too few"), std::string::npos) << r.reason;
  // Four GPS plus one BDS: 5 measurements for 5 unknowns is solvable (dof 0) ...
  const auto all = eightGps();
  sats = {all[0], all[2], all[4], all[6], {{System::BDS, 7}, 60, 50}};
  const WlsResult r5 = solveWls(makeRanges(sats, rx, clocks(10.0, 20.0)), plainOptions());
  EXPECT_TRUE(r5.valid) << r5.reason;
  EXPECT_EQ(r5.dof, 0);
  EXPECT_FALSE(r5.consistent);  // untestable
  // ... but three GPS plus one BDS is not (4 for 5 unknowns).
  sats.erase(sats.begin());
  const WlsResult r4 = solveWls(makeRanges(sats, rx, clocks(10.0, 20.0)), plainOptions());
  EXPECT_FALSE(r4.valid);
  EXPECT_NE(r4.reason.find("too few"), std::string::npos) << r4.reason;
}

TEST(SppWls, NoisyDataWithinExpectedSigma) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(42);
  const double sigma = 2.0;
  const int trials = 400;
  double nees = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < trials; ++k) {
    const auto meas = makeRanges(eightGps(), rx, clocks(100.0), sigma, &rng, sigma * sigma);
    const WlsResult r = solveWls(meas, plainOptions(), rx);
    ASSERT_TRUE(r.valid) << r.reason;
    const Eigen::Vector3d e = r.pos - rx;
    nees += e.dot(r.pos_cov.ldlt().solve(e));
    mean += e;
  }
  nees /= trials;
  mean /= trials;
  EXPECT_NEAR(nees, 3.0, 0.35);  // normalised estimation error squared ~ chi2(3)
  EXPECT_LT(mean.norm(), 0.5);   // unbiased
}

TEST(SppWls, DopsHandComputedCase) {
  // Zenith plus three satellites on the horizon 120 deg apart. With rows [e n u 1]:
  // H^T H = diag(1.5, 1.5) (+) [[1, 1], [1, 4]], so Qee = Qnn = 2/3, Quu = 4/3, Qtt = 1/3.
  const std::vector<AzEl> azel = {{0.0, kPi / 2}, {0.0, 0.0}, {120 * kDeg, 0.0}, {240 * kDeg, 0.0}};
  const auto d = computeDops(azel, {0, 0, 0, 0});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->hdop, std::sqrt(4.0 / 3.0), 1e-12);
  EXPECT_NEAR(d->vdop, std::sqrt(4.0 / 3.0), 1e-12);
  EXPECT_NEAR(d->pdop, std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_NEAR(d->tdop, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_NEAR(d->gdop, std::sqrt(3.0), 1e-12);
  // Same geometry through the solver.
  const Eigen::Vector3d rx = receiverEcef();
  const std::vector<SynthSat> sats = {{{System::GPS, 1}, 0, 90},
                                      {{System::GPS, 2}, 0, 0},
                                      {{System::GPS, 3}, 120, 0},
                                      {{System::GPS, 4}, 240, 0}};
  const WlsResult r = solveWls(makeRanges(sats, rx, clocks(0.0)), plainOptions(), rx);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.dops.gdop, std::sqrt(3.0), 1e-6);
}

TEST(SppWls, DopsSingularAndTooFew) {
  EXPECT_FALSE(computeDops({{0, 1}, {1, 1}, {2, 1}}, {0, 0, 0}).has_value());
  // Four satellites at the same elevation and azimuth spread: u and clock are inseparable.
  const std::vector<AzEl> ring = {{0, 0.5}, {kPi / 2, 0.5}, {kPi, 0.5}, {1.5 * kPi, 0.5}, {1.0, 0.5}};
  EXPECT_FALSE(computeDops(ring, {0, 0, 0, 0, 0}).has_value());
}

TEST(SppWls, LargeGdopIsRejected) {
  const Eigen::Vector3d rx = receiverEcef();
  // All satellites in a narrow cone: poor geometry.
  const std::vector<SynthSat> sats = {{{System::GPS, 1}, 10, 60}, {{System::GPS, 2}, 14, 63},
                                      {{System::GPS, 3}, 6, 64},  {{System::GPS, 4}, 11, 67},
                                      {{System::GPS, 5}, 9, 61}};
  WlsOptions o = plainOptions();
  o.max_gdop = 30.0;
  const WlsResult r = solveWls(makeRanges(sats, rx, clocks(0.0)), o, rx);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("GDOP"), std::string::npos) << r.reason;
  EXPECT_GT(r.dops.gdop, 30.0);
}

TEST(SppRaim, DetectsAndExcludesFiftyMetreFault) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(7);
  auto sats = eightGps();
  sats.push_back({{System::GPS, 9}, 120, 70});
  for (size_t bad = 0; bad < sats.size(); ++bad) {
    auto meas = makeRanges(sats, rx, clocks(50.0), 1.0, &rng, 1.0);
    meas[bad].pr_m += 50.0;
    WlsOptions o = plainOptions();
    o.raim_fde = true;
    const WlsResult r = solveWls(meas, o, rx);
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_TRUE(r.excluded[bad]) << "fault on " << bad;
    EXPECT_FALSE(r.used[bad]);
    EXPECT_EQ(r.num_excluded, 1);
    EXPECT_TRUE(r.consistent);
    EXPECT_LT((r.pos - rx).norm(), 8.0);
    // Without FDE the fault pulls the solution and fails the test.
    const WlsResult plain = solveWls(meas, plainOptions(), rx);
    EXPECT_FALSE(plain.consistent);
  }
}

TEST(SppRaim, ExcludesTwoFaults) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(11);
  auto sats = eightGps();
  sats.push_back({{System::GPS, 9}, 120, 70});
  sats.push_back({{System::GPS, 10}, 270, 75});
  auto meas = makeRanges(sats, rx, clocks(0.0), 1.0, &rng, 1.0);
  meas[2].pr_m += 60.0;
  meas[6].pr_m -= 45.0;
  WlsOptions o = plainOptions();
  o.raim_fde = true;
  const WlsResult r = solveWls(meas, o, rx);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_TRUE(r.excluded[2]);
  EXPECT_TRUE(r.excluded[6]);
  EXPECT_EQ(r.num_excluded, 2);
  EXPECT_TRUE(r.consistent);
}

TEST(SppRaim, FalseAlarmRateNearPfaOnCleanData) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(2024);
  WlsOptions o = plainOptions();
  o.raim_fde = true;
  o.raim_pfa = 0.01;
  const int trials = 3000;
  int alarms = 0;
  for (int k = 0; k < trials; ++k) {
    const auto meas = makeRanges(eightGps(), rx, clocks(0.0), 1.0, &rng, 1.0);
    const WlsResult r = solveWls(meas, o, rx);
    ASSERT_TRUE(r.valid);
    if (r.num_excluded > 0) ++alarms;
  }
  // Expected 30 +- 5.5 (binomial); allow a wide band.
  EXPECT_GT(alarms, 12);
  EXPECT_LT(alarms, 50);
}

TEST(SppRaim, NoExclusionOnCleanDataAtDefaultPfa) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(5);
  WlsOptions o = plainOptions();
  o.raim_fde = true;
  const auto meas = makeRanges(eightGps(), rx, clocks(0.0), 1.0, &rng, 1.0);
  const WlsResult r = solveWls(meas, o, rx);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.num_excluded, 0);
  for (bool e : r.excluded) EXPECT_FALSE(e);
}

TEST(SppRaim, GenericFdeStopsWhenUntestable) {
  // A fit that always fails the test: exclusion stops at max_exclusions or when dof reaches 0.
  int calls = 0;
  SubsetFitFn fn = [&](const std::vector<char>& act) {
    ++calls;
    int n = 0;
    for (char a : act) n += a;
    return SubsetFitStats{true, 1e6, n - 4};
  };
  const FdeOutcome out = faultDetectionExclusion(std::vector<char>(6, 1), fn, 1e-3, 5);
  EXPECT_FALSE(out.consistent);
  EXPECT_EQ(out.exclusions, 1);  // 6 -> 5 (dof 1); a further exclusion would give dof 0
  EXPECT_GT(calls, 1);
}

TEST(SppRobust, IggWeightFunction) {
  EXPECT_EQ(iggWeight(0.5, 2.0, 5.0), 1.0);
  EXPECT_EQ(iggWeight(-2.0, 2.0, 5.0), 1.0);
  EXPECT_EQ(iggWeight(5.5, 2.0, 5.0), 0.0);
  EXPECT_NEAR(iggWeight(3.5, 2.0, 5.0), 2.0 / 3.5 * 0.25, 1e-12);
  EXPECT_NEAR(iggWeight(-3.5, 2.0, 5.0), 2.0 / 3.5 * 0.25, 1e-12);
}

TEST(SppRobust, RejectsFaultWithoutRaim) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(3);
  auto sats = eightGps();
  sats.push_back({{System::GPS, 9}, 120, 70});
  sats.push_back({{System::GPS, 10}, 270, 75});
  auto meas = makeRanges(sats, rx, clocks(0.0), 1.0, &rng, 1.0);
  meas[4].pr_m += 40.0;
  WlsOptions o = plainOptions();
  o.robust = true;
  const WlsResult r = solveWls(meas, o, rx);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.weight[4], 0.0);
  EXPECT_TRUE(r.excluded[4]);
  EXPECT_LT((r.pos - rx).norm(), 6.0);
  const WlsResult plain = solveWls(meas, plainOptions(), rx);
  EXPECT_GT((plain.pos - rx).norm(), (r.pos - rx).norm());
}

TEST(SppRobust, CleanDataKeepsFullRedundancyAndExactSolution) {
  const Eigen::Vector3d rx = receiverEcef();
  WlsOptions o;  // robust and FDE both on
  o.robust = true;
  const WlsResult r = solveWls(makeRanges(eightGps(), rx, clocks(7.0)), o);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.pos - rx).norm(), 1e-4);
  EXPECT_EQ(r.num_excluded, 0);
  for (double w : r.weight) EXPECT_EQ(w, 1.0);
}

namespace {

std::vector<SynthSat> twelveGps() {
  auto s = eightGps();
  s.push_back({{System::GPS, 9}, 120, 70});
  s.push_back({{System::GPS, 10}, 270, 75});
  s.push_back({{System::GPS, 11}, 60, 18});
  s.push_back({{System::GPS, 12}, 175, 32});
  return s;
}

}  // namespace

TEST(SppConsensus, RecoversFromThreeFaultsThatDefeatLeastSquares) {
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(21);
  auto meas = makeRanges(twelveGps(), rx, clocks(30.0), 0.5, &rng, 0.25);
  meas[4].pr_m += 35.0;   // low satellite: high leverage
  meas[6].pr_m += 50.0;
  meas[10].pr_m += 70.0;
  WlsOptions o = plainOptions();
  o.robust = true;
  o.consensus = true;
  const WlsResult r = solveWls(meas, o);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_LT((r.pos - rx).norm(), 2.0);
  for (size_t i : {4u, 6u, 10u}) EXPECT_TRUE(r.excluded[i]) << i;
  EXPECT_EQ(r.num_excluded, 3);
  const WlsResult plain = solveWls(meas, plainOptions());
  EXPECT_GT((plain.pos - rx).norm(), 10.0);
  // Deterministic: the same input gives the same answer.
  const WlsResult again = solveWls(meas, o);
  EXPECT_EQ((again.pos - r.pos).norm(), 0.0);
}

TEST(SppConsensus, TooFewForASubsetReturnsEmpty) {
  const Eigen::Vector3d rx = receiverEcef();
  auto sats = eightGps();
  sats.resize(5);
  const auto meas = makeRanges(sats, rx, clocks(0.0));
  WlsOptions o;
  Eigen::Vector3d p;
  EXPECT_TRUE(consensusWeights(meas, std::vector<char>(5, 1), rx, o, &p).empty());
}

TEST(SppTwoSided, VarianceFollowsTheResidualSign) {
  RangeMeasurement m;
  m.variance_m2 = 100.0;
  EXPECT_EQ(varianceFor(m, -3.0), 100.0);  // one-sided when variance_neg_m2 is 0
  m.variance_neg_m2 = 4.0;
  EXPECT_EQ(varianceFor(m, 3.0), 100.0);
  EXPECT_EQ(varianceFor(m, -3.0), 4.0);
}

TEST(SppTwoSided, PositiveBiasesOnWeakSignalsPullLessThanSymmetricWeights) {
  // Four weak satellites carry positive (NLOS-like) biases. With a two-sided model (large
  // variance only for positive residuals) the fit stays near the truth; the same large
  // variance on both sides lets the biases pull the clock and height.
  const Eigen::Vector3d rx = receiverEcef();
  std::mt19937 rng(4);
  auto meas = makeRanges(twelveGps(), rx, clocks(0.0), 0.5, &rng, 0.25);
  for (size_t i : {1u, 3u, 5u, 7u}) {
    meas[i].pr_m += 25.0;
    meas[i].variance_m2 = 400.0;
  }
  const WlsResult sym = solveWls(meas, plainOptions());
  for (size_t i : {1u, 3u, 5u, 7u}) meas[i].variance_neg_m2 = 0.25;
  const WlsResult two = solveWls(meas, plainOptions());
  ASSERT_TRUE(sym.valid && two.valid);
  EXPECT_LT((two.pos - rx).norm(), (sym.pos - rx).norm());
  // Noiseless, unbiased data: two-sided weights change nothing.
  auto clean = makeRanges(twelveGps(), rx, clocks(5.0));
  for (auto& m : clean) m.variance_neg_m2 = 0.01;
  const WlsResult exact = solveWls(clean, plainOptions());
  ASSERT_TRUE(exact.valid) << exact.reason;
  EXPECT_LT((exact.pos - rx).norm(), 1e-4);
}

TEST(SppClockPrior, InterSystemOffsetConstraintAddsRedundancy) {
  const Eigen::Vector3d rx = receiverEcef();
  const auto all = eightGps();
  // Three GPS and one BDS: 4 ranges for 5 unknowns, solvable only with the clock prior.
  const std::vector<SynthSat> sats = {all[0], all[2], all[4], {{System::BDS, 7}, 250, 35}};
  const auto meas = makeRanges(sats, rx, clocks(1000.0, 1012.5));
  EXPECT_FALSE(solveWls(meas, plainOptions(), rx).valid);
  ClockPrior prior;
  prior.valid[static_cast<size_t>(systemIndex(System::GPS))] = true;
  prior.valid[static_cast<size_t>(systemIndex(System::BDS))] = true;
  prior.offset_m[static_cast<size_t>(systemIndex(System::BDS))] = 12.5;
  prior.sigma_m = 0.5;
  const WlsResult r = solveWls(meas, plainOptions(), rx, &prior);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.num_constraints, 1);
  EXPECT_EQ(r.dof, 0);
  EXPECT_LT((r.pos - rx).norm(), 1e-3);
  EXPECT_NEAR(r.clock_m[static_cast<size_t>(systemIndex(System::BDS))], 1012.5, 1e-3);
  // A prior for a single system constrains nothing.
  ClockPrior lone;
  lone.valid[0] = true;
  EXPECT_FALSE(lone.any());
  EXPECT_FALSE(solveWls(meas, plainOptions(), rx, &lone).valid);
}

TEST(SppClockPrior, WrongPriorIsVisibleInTheResiduals) {
  const Eigen::Vector3d rx = receiverEcef();
  auto sats = eightGps();
  sats.push_back({{System::BDS, 7}, 60, 50});
  sats.push_back({{System::BDS, 9}, 180, 30});
  const auto meas = makeRanges(sats, rx, clocks(0.0, 20.0));
  ClockPrior prior;
  prior.valid[0] = true;
  prior.valid[static_cast<size_t>(systemIndex(System::BDS))] = true;
  prior.offset_m[static_cast<size_t>(systemIndex(System::BDS))] = 20.0;
  prior.sigma_m = 1.0;
  const WlsResult good = solveWls(meas, plainOptions(), rx, &prior);
  ASSERT_TRUE(good.valid);
  EXPECT_LT(good.chi2, 1e-6);
  prior.offset_m[static_cast<size_t>(systemIndex(System::BDS))] = 40.0;  // 20 sigma off
  const WlsResult bad = solveWls(meas, plainOptions(), rx, &prior);
  ASSERT_TRUE(bad.valid);
  EXPECT_GT(bad.chi2, 10.0);
}
