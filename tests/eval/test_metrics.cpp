// Error statistics on error sets with known answers.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

#include "eval/metrics.h"

using namespace canyon;

namespace {

MatchResult withErrors(const std::vector<std::pair<Quality, Eigen::Vector3d>>& errs, std::size_t expected) {
  MatchResult m;
  m.solution_epochs = errs.size();
  m.expected_epochs = expected;
  int i = 0;
  for (const auto& [q, e] : errs) m.errors.push_back({GpsTime::fromWeekTow(2300, i++), q, e, false});
  return m;
}

}  // namespace

TEST(Metrics, PercentileByLinearInterpolation) {
  std::vector<double> v;
  for (int i = 10; i >= 1; --i) v.push_back(i);  // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile(v, 50), 5.5);
  EXPECT_DOUBLE_EQ(percentile(v, 68), 7.12);
  EXPECT_DOUBLE_EQ(percentile(v, 95), 9.55);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 10.0);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({7}, 95), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(Metrics, ConstantOffsetGivesHorizontalRmsFive) {
  const std::vector<Eigen::Vector3d> e(100, Eigen::Vector3d(3, 4, 0));
  const ErrorStats s = errorStats(e);
  EXPECT_EQ(s.epochs, 100u);
  EXPECT_DOUBLE_EQ(s.rms_e, 3.0);
  EXPECT_DOUBLE_EQ(s.rms_n, 4.0);
  EXPECT_DOUBLE_EQ(s.rms_u, 0.0);
  EXPECT_DOUBLE_EQ(s.rms_h, 5.0);
  EXPECT_DOUBLE_EQ(s.rms_3d, 5.0);
  EXPECT_DOUBLE_EQ(s.mean_e, 3.0);
  EXPECT_DOUBLE_EQ(s.mean_n, 4.0);
  EXPECT_DOUBLE_EQ(s.p50_h, 5.0);
  EXPECT_DOUBLE_EQ(s.p95_3d, 5.0);
  EXPECT_DOUBLE_EQ(s.max_3d, 5.0);
}

TEST(Metrics, VerticalSetWithKnownPercentilesAndBias) {
  std::vector<Eigen::Vector3d> e;
  for (int i = 1; i <= 5; ++i) e.emplace_back(0, 0, -i);
  const ErrorStats s = errorStats(e);
  EXPECT_DOUBLE_EQ(s.rms_u, std::sqrt(11.0));
  EXPECT_DOUBLE_EQ(s.mean_u, -3.0);
  EXPECT_DOUBLE_EQ(s.rms_h, 0.0);
  EXPECT_DOUBLE_EQ(s.p50_3d, 3.0);
  EXPECT_DOUBLE_EQ(s.p68_3d, 3.72);
  EXPECT_DOUBLE_EQ(s.p95_3d, 4.8);
  EXPECT_DOUBLE_EQ(s.max_3d, 5.0);
}

TEST(Metrics, WrongFixesFixRateAndAvailability) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const MatchResult m = withErrors({{Quality::Fixed, 0.05 * x},
                                    {Quality::Fixed, 0.20 * x},
                                    {Quality::Fixed, 0.09 * x},
                                    {Quality::Fixed, Eigen::Vector3d(0.0, 0.06, 0.09)},  // 3D 0.108
                                    {Quality::Float, 1.0 * x}},
                                   10);
  const EvalMetrics r = computeMetrics(m);
  EXPECT_EQ(r.fixed_epochs, 4u);
  EXPECT_EQ(r.wrong_fixes, 2u);
  EXPECT_DOUBLE_EQ(r.all.wrong_fix_rate, 0.5);
  EXPECT_DOUBLE_EQ(r.fixed.wrong_fix_rate, 0.5);
  EXPECT_DOUBLE_EQ(r.all.fix_rate, 0.8);
  EXPECT_DOUBLE_EQ(r.fixed.fix_rate, 1.0);
  EXPECT_DOUBLE_EQ(r.all.availability, 0.5);
  EXPECT_DOUBLE_EQ(r.fixed.availability, 0.4);
  EXPECT_EQ(r.all.epochs, 5u);
  EXPECT_EQ(r.fixed.epochs, 4u);
  EXPECT_DOUBLE_EQ(r.fixed.error.max_3d, 0.2);
  EXPECT_DOUBLE_EQ(r.all.error.max_3d, 1.0);
  EXPECT_TRUE(r.match.errors.empty()) << "metrics keep the counts, not the per-epoch errors";
}

TEST(Metrics, EmptyGroupsAreNaN) {
  const EvalMetrics r = computeMetrics(withErrors({{Quality::Float, Eigen::Vector3d(1, 0, 0)}}, 1));
  EXPECT_EQ(r.fixed.epochs, 0u);
  EXPECT_TRUE(std::isnan(r.fixed.error.rms_3d));
  EXPECT_TRUE(std::isnan(r.all.wrong_fix_rate));
  EXPECT_DOUBLE_EQ(r.all.fix_rate, 0.0);
  const EvalMetrics none = computeMetrics(MatchResult{});
  EXPECT_TRUE(std::isnan(none.all.availability));
  EXPECT_TRUE(std::isnan(none.all.error.p50_h));
}

TEST(Metrics, AvailabilityIsCappedAtOne) {
  const EvalMetrics r = computeMetrics(withErrors({{Quality::Fixed, Eigen::Vector3d::Zero()}, {Quality::Fixed, Eigen::Vector3d::Zero()}, {Quality::Fixed, Eigen::Vector3d::Zero()}}, 2));
  EXPECT_DOUBLE_EQ(r.all.availability, 1.0);
}

// Errors drawn from the covariance that the solution reports: NEES is chi^2 with 3 degrees of
// freedom. The same errors with a covariance 100 times too small are caught, and epochs without a
// covariance are left out of the count.
TEST(Metrics, ConsistencyOfTheSolutionCovariance) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix3d C;
  C << 0.04, 0.01, 0.0, 0.01, 0.09, -0.02, 0.0, -0.02, 0.25;
  const Eigen::Matrix3d L = C.llt().matrixL();
  MatchResult honest, over;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d e = L * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const GpsTime t = GpsTime::fromWeekTow(2300, i);
    honest.errors.push_back({t, Quality::Float, e, false, C});
    over.errors.push_back({t, Quality::Float, e, false, C / 100.0});
  }
  honest.errors.push_back({GpsTime::fromWeekTow(2300, 20000), Quality::Float, Eigen::Vector3d(9, 9, 9), false,
                           Eigen::Matrix3d::Zero()});  // no covariance: not counted
  const EvalMetrics h = computeMetrics(honest), o = computeMetrics(over);
  EXPECT_EQ(h.all.covariance_epochs, 20000u);
  EXPECT_NEAR(h.all.inside_3sigma, 0.9973, 0.002);
  EXPECT_NEAR(h.all.median_nees, kNeesMedian, 0.08);
  EXPECT_LT(o.all.inside_3sigma, 0.05);
  EXPECT_NEAR(o.all.median_nees, 100.0 * kNeesMedian, 8.0);
  EXPECT_TRUE(std::isnan(h.fixed.inside_3sigma));  // no fixed epochs
}
