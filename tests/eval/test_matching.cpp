// Time matching, interpolation, ENU errors and the availability denominator.
#include <gtest/gtest.h>

#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "eval/matching.h"

using namespace canyon;

namespace {

const Eigen::Vector3d kOrigin = geodeticToEcef({22.3 * kDeg, 114.17 * kDeg, 10.0});
const GpsTime kT0 = GpsTime::fromWeekTow(2051, 46700.0);

SolutionEpoch epoch(double t_s, const Eigen::Vector3d& enu, Quality q = Quality::Fixed) {
  SolutionEpoch e;
  e.time = kT0 + t_s;
  e.pos = enuToEcef(enu, kOrigin);
  e.quality = q;
  return e;
}

// Truth moving east at 1 m/s, one epoch every `dt` seconds over [0, duration].
std::vector<SolutionEpoch> eastTruth(double dt, double duration) {
  std::vector<SolutionEpoch> t;
  for (int i = 0; i * dt <= duration + 1e-9; ++i) t.push_back(epoch(i * dt, {i * dt, 0, 0}));
  return t;
}

}  // namespace

TEST(Matching, ExactWithinOneMillisecond) {
  const auto truth = eastTruth(1.0, 10.0);
  bool interp = true;
  const auto p = truthAt(truth, kT0 + 3.0005, {}, &interp);
  ASSERT_TRUE(p);
  EXPECT_FALSE(interp);
  EXPECT_LT((*p - truth[3].pos).norm(), 1e-9);
  const auto q = truthAt(truth, kT0 + 2.9995, {}, &interp);
  ASSERT_TRUE(q);
  EXPECT_FALSE(interp);
  EXPECT_LT((*q - truth[3].pos).norm(), 1e-9);
}

TEST(Matching, LinearInterpolationBetweenNeighbours) {
  const auto truth = eastTruth(1.0, 10.0);
  const MatchResult m = matchToTruth({epoch(4.25, {4.25, 0, 0}), epoch(7.5, {7.5, 0.1, -0.2})}, truth);
  ASSERT_EQ(m.errors.size(), 2u);
  EXPECT_TRUE(m.errors[0].interpolated);
  EXPECT_LT(m.errors[0].enu.norm(), 1e-6);
  EXPECT_NEAR(m.errors[1].enu.x(), 0.0, 1e-6);
  EXPECT_NEAR(m.errors[1].enu.y(), 0.1, 1e-6);
  EXPECT_NEAR(m.errors[1].enu.z(), -0.2, 1e-6);
}

TEST(Matching, NoInterpolationAcrossGapsOrOutsideTruth) {
  std::vector<SolutionEpoch> truth{epoch(0, Eigen::Vector3d::Zero()), epoch(1.5, {1.5, 0, 0}), epoch(3.6, {3.6, 0, 0})};
  MatchOptions opt;
  EXPECT_TRUE(truthAt(truth, kT0 + 1.0, opt));    // 1.5 s apart: interpolated
  EXPECT_FALSE(truthAt(truth, kT0 + 2.0, opt));   // 2.1 s apart: a gap
  EXPECT_FALSE(truthAt(truth, kT0 - 0.5, opt));   // before the truth
  EXPECT_FALSE(truthAt(truth, kT0 + 3.7, opt));   // after it
  EXPECT_TRUE(truthAt(truth, kT0 + 3.6009, opt));  // within 1 ms of the last epoch
  const MatchResult m = matchToTruth({epoch(1.0, {1, 0, 0}), epoch(2.0, {2, 0, 0}), epoch(5.0, {5, 0, 0}),
                                      epoch(0.5, Eigen::Vector3d::Zero(), Quality::None)},
                                     truth);
  EXPECT_EQ(m.errors.size(), 1u);
  EXPECT_EQ(m.unmatched, 2u);
  EXPECT_EQ(m.no_solution, 1u);
  EXPECT_EQ(m.solution_epochs, 4u);
}

TEST(Matching, ErrorInTheEnuFrameOfTheTruthPoint) {
  // Far from the frame origin the ECEF difference must still come out as the local E, N, U.
  const Eigen::Vector3d far = geodeticToEcef({-45.0 * kDeg, -70.0 * kDeg, 300.0});
  SolutionEpoch t;
  t.time = kT0;
  t.pos = far;
  SolutionEpoch s = t;
  s.pos = enuToEcef({1.0, 2.0, 3.0}, far);
  s.quality = Quality::Float;
  const MatchResult m = matchToTruth({s}, {t});
  ASSERT_EQ(m.errors.size(), 1u);
  EXPECT_LT((m.errors[0].enu - Eigen::Vector3d(1, 2, 3)).norm(), 1e-6);
  EXPECT_EQ(m.errors[0].quality, Quality::Float);
}

TEST(Matching, TruthOrderDoesNotMatter) {
  auto truth = eastTruth(1.0, 5.0);
  std::swap(truth[1], truth[4]);
  const MatchResult m = matchToTruth({epoch(1.5, {1.5, 0, 0})}, truth);
  ASSERT_EQ(m.errors.size(), 1u);
  EXPECT_LT(m.errors[0].enu.norm(), 1e-6);
}

TEST(Matching, AvailabilityCountsMissingSolutionEpochs) {
  // Truth 0..99 s at 1 Hz; solution 10..89 s at 1 Hz with 8 epochs missing.
  std::vector<SolutionEpoch> sol;
  for (int i = 10; i <= 89; ++i)
    if (i % 10 != 5) sol.push_back(epoch(i, {double(i), 0, 0}));
  const MatchResult m = matchToTruth(sol, eastTruth(1.0, 99.0));
  EXPECT_EQ(m.errors.size(), 72u);
  EXPECT_EQ(m.truth_epochs_in_span, 80u);
  EXPECT_EQ(m.expected_epochs, 80u);
  EXPECT_DOUBLE_EQ(m.nominal_interval_s, 1.0);
}

TEST(Matching, AvailabilityWithDifferentRates) {
  // Dense truth (10 Hz) and a 1 Hz solution: expected is the solution's own rate.
  std::vector<SolutionEpoch> sol;
  for (int i = 0; i <= 20; ++i) sol.push_back(epoch(i, {double(i), 0, 0}));
  EXPECT_EQ(matchToTruth(sol, eastTruth(0.1, 30.0)).expected_epochs, 21u);
  // Sparse truth (1 Hz) and a 5 Hz solution: every 5 Hz epoch could be matched by interpolation.
  std::vector<SolutionEpoch> fast;
  for (int i = 0; i <= 50; ++i) fast.push_back(epoch(0.2 * i, {0.2 * i, 0, 0}));
  const MatchResult m = matchToTruth(fast, eastTruth(1.0, 30.0));
  EXPECT_EQ(m.expected_epochs, 51u);
  EXPECT_EQ(m.errors.size(), 51u);
  // Truth with a 10 s hole: the grid points inside it are not expected.
  std::vector<SolutionEpoch> holed;
  for (const auto& t : eastTruth(1.0, 30.0))
    if (t.time - kT0 < 9.5 || t.time - kT0 > 19.5) holed.push_back(t);
  EXPECT_EQ(matchToTruth(sol, holed).expected_epochs, 11u);  // 0..9 and 20
}

TEST(Matching, FixedTruthPoint) {
  std::vector<SolutionEpoch> sol;
  for (int i = 0; i < 10; ++i)
    if (i != 4) sol.push_back(epoch(i, {3, 4, 0}));
  sol.push_back(epoch(10, Eigen::Vector3d::Zero(), Quality::None));  // an epoch without solution still spans time
  const MatchResult m = matchToPoint(sol, kOrigin);
  EXPECT_EQ(m.errors.size(), 9u);
  EXPECT_EQ(m.no_solution, 1u);
  EXPECT_EQ(m.expected_epochs, 11u);
  for (const auto& e : m.errors) EXPECT_LT((e.enu - Eigen::Vector3d(3, 4, 0)).norm(), 1e-6);
}

TEST(Matching, ParseTruthPoint) {
  const Eigen::Vector3d p = parseTruthPoint("35.13469901, 136.97757549,104.8626");
  const Geodetic g = ecefToGeodetic(p);
  EXPECT_NEAR(g.lat / kDeg, 35.13469901, 1e-10);
  EXPECT_NEAR(g.lon / kDeg, 136.97757549, 1e-10);
  EXPECT_NEAR(g.h, 104.8626, 1e-6);
  EXPECT_THROW(parseTruthPoint("35.1,136.9"), UsageError);
  EXPECT_THROW(parseTruthPoint("35.1,136.9,1,2"), UsageError);
  EXPECT_THROW(parseTruthPoint("35.1,abc,1"), UsageError);
  EXPECT_THROW(parseTruthPoint("95,0,0"), UsageError);
  EXPECT_THROW(parseTruthPoint(""), UsageError);
}
