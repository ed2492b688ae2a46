// Ratio test, success rates, partial fixing, wide lane first and residual validation, on float
// ambiguities simulated from true integers with the covariance of a double-difference model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "gnss/ambiguity_resolution.h"

namespace canyon::gnss {
namespace {

constexpr double kC = 299792458.0;
constexpr double kLambda1 = kC / 1575.42e6;
constexpr double kLambda2 = kC / 1227.60e6;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Float-ambiguity covariance (cycles^2) of a static double-difference model: unknowns
/// [baseline (3), DD ionosphere (n, if iono_sigma > 0), N1 (n), N2 (n, if dual)], code sigma
/// 0.3 m and phase sigma 3 mm at zenith (undifferenced, 1/sin^2(el) law), satellites moving
/// slowly across `epochs` epochs `dt` seconds apart. The ionosphere (L1 delay, constant over the
/// span) has a prior 0 +- iono_sigma; 0 means a short baseline without it. Satellites listed in
/// `low` (DD index) are put at 8 deg elevation.
struct DdModel {
  Eigen::MatrixXd Q;        ///< covariance of the ambiguities [N1; N2]
  std::vector<double> el;   ///< rad, one per double difference
};
DdModel simulateDdModel(int n_dd, int epochs, double dt, bool dual, std::mt19937& rng,
                        double iono_sigma = 0.0, const std::vector<int>& low = {}) {
  std::uniform_real_distribution<double> uel(15 * kDeg, 75 * kDeg), uaz(0, 360 * kDeg);
  const int ns = n_dd + 1;
  std::vector<double> el(static_cast<size_t>(ns)), az(static_cast<size_t>(ns));
  for (int i = 0; i < ns; ++i) {
    el[static_cast<size_t>(i)] = i == 0 ? 80 * kDeg : uel(rng);
    az[static_cast<size_t>(i)] = uaz(rng);
  }
  for (int k : low) el[static_cast<size_t>(k + 1)] = 8 * kDeg;
  const int nf = dual ? 2 : 1;
  const int ni = iono_sigma > 0 ? n_dd : 0;
  const int n0 = 3 + ni;  // first ambiguity column
  const int np = n0 + nf * n_dd;
  const double gamma = (kLambda2 * kLambda2) / (kLambda1 * kLambda1);  // (f1/f2)^2
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(np, np);
  if (ni > 0) normal.block(3, 3, ni, ni).diagonal().setConstant(1.0 / (iono_sigma * iono_sigma));
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n_dd, ns);  // DD operator, reference satellite 0
  C.col(0).setConstant(-1.0);
  C.rightCols(n_dd).setIdentity();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n_dd, n_dd);
  for (int t = 0; t < epochs; ++t) {
    Eigen::MatrixXd U(ns, 3);
    Eigen::VectorXd var(ns);
    for (int i = 0; i < ns; ++i) {
      const double e = el[static_cast<size_t>(i)] + 1e-4 * t * dt * ((i % 2) ? 1 : -1);
      const double a = az[static_cast<size_t>(i)] + 2e-4 * t * dt;
      U.row(i) << std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e);
      var[i] = 2.0 / (std::sin(e) * std::sin(e));  // rover + base, relative to zenith sigma^2
    }
    const Eigen::MatrixXd W = (C * var.asDiagonal() * C.transpose()).inverse();
    for (int f = 0; f < nf; ++f) {
      const double mu = f == 0 ? 1.0 : gamma;  // ionospheric delay on this frequency / L1's
      Eigen::MatrixXd Hc = Eigen::MatrixXd::Zero(n_dd, np);
      Hc.leftCols(3) = C * U;
      if (ni > 0) Hc.block(0, 3, n_dd, n_dd) = mu * I;
      normal += Hc.transpose() * W * Hc / (0.3 * 0.3);
      Eigen::MatrixXd Hp = Hc;
      if (ni > 0) Hp.block(0, 3, n_dd, n_dd) = -mu * I;
      Hp.block(0, n0 + f * n_dd, n_dd, n_dd) = (f == 0 ? kLambda1 : kLambda2) * I;
      normal += Hp.transpose() * W * Hp / (0.003 * 0.003);
    }
  }
  const Eigen::MatrixXd Qall = normal.inverse();
  DdModel m;
  m.Q = Qall.bottomRightCorner(nf * n_dd, nf * n_dd);
  m.Q = 0.5 * (m.Q + m.Q.transpose());
  m.el.assign(el.begin() + 1, el.end());
  return m;
}

Eigen::VectorXd randomIntegers(Eigen::Index n, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(-1000000, 1000000);
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = u(rng);
  return z;
}

Eigen::VectorXd drawFloat(const Eigen::VectorXd& truth, const Eigen::MatrixXd& Q, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::VectorXd e(truth.size());
  for (Eigen::Index i = 0; i < e.size(); ++i) e[i] = g(rng);
  const Eigen::MatrixXd L = Q.llt().matrixL();
  return truth + L * e;
}

std::vector<AmbiguityInfo> infoFor(const DdModel& m) {
  std::vector<AmbiguityInfo> info(m.el.size());
  for (size_t i = 0; i < info.size(); ++i) {
    info[i].id = static_cast<int>(100 + i);
    info[i].elevation_rad = m.el[i];
    info[i].arc_epochs = 200;
  }
  return info;
}

TEST(AmbiguityStatistics, BootstrapSuccessRateOfDiagonalIsExact) {
  // For a diagonal Q integer rounding is optimal and its success rate is the product formula.
  Eigen::MatrixXd Q = Eigen::Vector3d(0.04, 0.09, 0.01).asDiagonal();
  const double expected = std::erf(0.5 / std::sqrt(2 * 0.04)) * std::erf(0.5 / std::sqrt(2 * 0.09)) *
                          std::erf(0.5 / std::sqrt(2 * 0.01));
  EXPECT_NEAR(bootstrapSuccessRate(Q), expected, 1e-12);
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  int ok = 0;
  const int trials = 40000;
  for (int t = 0; t < trials; ++t) {
    bool all = true;
    for (int i = 0; i < 3; ++i) all = all && std::abs(g(rng) * std::sqrt(Q(i, i))) < 0.5;
    ok += all;
  }
  EXPECT_NEAR(static_cast<double>(ok) / trials, expected, 0.01);
  EXPECT_EQ(bootstrapSuccessRate(Eigen::MatrixXd(-Q)), 0.0);
}

TEST(AmbiguityStatistics, BootstrapIsLowerBoundOfIlsSuccess) {
  std::mt19937 rng(21);
  const DdModel m = simulateDdModel(6, 1, 1.0, true, rng);
  const double ps = bootstrapSuccessRate(m.Q);
  const FfRatio ff = fixedFailureRateThreshold(m.Q, {.failure_rate = 1e-3, .samples = 4000});
  ASSERT_TRUE(ff.ok);
  EXPECT_LE(ps, 1.0 - ff.ils_failure + 0.02) << "P_boot " << ps << " P_ils " << 1 - ff.ils_failure;
}

TEST(AmbiguityStatistics, FixedFailureRateThreshold) {
  // A strong model needs no test; weaker models need larger thresholds, more so for lower P_f.
  Eigen::MatrixXd strong = Eigen::MatrixXd::Identity(5, 5) * 0.005;
  EXPECT_EQ(fixedFailureRateThreshold(strong).threshold, 1.0);
  Eigen::MatrixXd weak = Eigen::MatrixXd::Identity(5, 5) * 0.06;
  const FfRatio loose = fixedFailureRateThreshold(weak, {.failure_rate = 1e-2, .samples = 20000});
  const FfRatio tight = fixedFailureRateThreshold(weak, {.failure_rate = 1e-3, .samples = 20000});
  EXPECT_GT(loose.threshold, 1.0);
  EXPECT_GT(tight.threshold, loose.threshold);
  EXPECT_GT(loose.ils_failure, 1e-2);
  // The threshold does what it promises on fresh draws.
  std::mt19937 rng(77);
  int accepted_wrong = 0;
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd a = drawFloat(Eigen::VectorXd::Zero(5), weak, rng);
    const LambdaResult r = lambdaSearch(a, weak, 2);
    if (ratioStatistic(r) >= loose.threshold && !r.candidates.col(0).isZero(0)) ++accepted_wrong;
  }
  EXPECT_LT(static_cast<double>(accepted_wrong) / trials, 1.6e-2);
}

TEST(AmbiguityResolution, RatioTestRefusesAmbiguousCase) {
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(5, 5) * 0.01;
  Eigen::VectorXd a(5);
  a << 10.5, 3.0, -2.0, 7.0, 1.0;  // first ambiguity exactly halfway
  const LambdaResult r = lambdaSearch(a, Q, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(ratioStatistic(r), 1.0, 1e-9);
  ParOptions opt;
  opt.min_ambiguities = 5;
  const ParResult p = resolvePartial(a, Q, {}, opt);
  EXPECT_FALSE(p.fixed);
  EXPECT_NEAR(p.ratio, 1.0, 1e-9);
  // Nearly halfway still refuses; a clear case passes.
  a[0] = 10.45;
  EXPECT_FALSE(resolvePartial(a, Q, {}, opt).fixed);
  a[0] = 10.1;
  const ParResult clear = resolvePartial(a, Q, {}, opt);
  EXPECT_TRUE(clear.fixed);
  EXPECT_EQ(clear.fixed_amb[0], 10.0);
}

TEST(AmbiguityResolution, FullSetFixesStrongModel) {
  std::mt19937 rng(31);
  int fixed = 0, wrong = 0;
  for (int t = 0; t < 50; ++t) {
    const DdModel m = simulateDdModel(8, 5, 1.0, true, rng);
    const Eigen::VectorXd truth = randomIntegers(m.Q.rows(), rng);
    const ParResult p = resolvePartial(drawFloat(truth, m.Q, rng), m.Q, {}, {});
    if (!p.fixed) continue;
    ++fixed;
    wrong += p.fixed_amb != truth;
    EXPECT_TRUE(p.dropped.empty());
  }
  EXPECT_GE(fixed, 45);
  EXPECT_EQ(wrong, 0);
}

TEST(AmbiguityResolution, FixedFailureRateThresholdInPartialFixing) {
  std::mt19937 rng(33);
  const DdModel m = simulateDdModel(8, 5, 1.0, true, rng);
  const Eigen::VectorXd truth = randomIntegers(m.Q.rows(), rng);
  ParOptions opt;
  opt.ffrt_failure_rate = 1e-3;
  opt.ffrt_samples = 2000;
  const ParResult p = resolvePartial(drawFloat(truth, m.Q, rng), m.Q, {}, opt);
  ASSERT_TRUE(p.fixed);
  EXPECT_EQ(p.fixed_amb, truth);
  EXPECT_EQ(p.ratio_threshold, 1.0);  // strong model: the ILS failure rate is already < P_f
}

TEST(AmbiguityResolution, PartialDropsBiasedLowElevationAmbiguities) {
  std::mt19937 rng(41);
  int recovered = 0;
  const int trials = 30;
  for (int t = 0; t < trials; ++t) {
    // Single frequency; satellites 2 and 7 low (8 deg), with half a cycle of unmodelled bias
    // (multipath) on top of their larger variance.
    const DdModel m = simulateDdModel(10, 5, 1.0, false, rng, 0.0, {2, 7});
    const Eigen::MatrixXd Q = m.Q / 30.0;  // as if 150 epochs: the clean subset is strong
    const Eigen::VectorXd truth = randomIntegers(10, rng);
    Eigen::VectorXd a = drawFloat(truth, Q, rng);
    const std::vector<AmbiguityInfo> info = infoFor(m);
    for (int k : {2, 7}) a[k] += 0.5;
    const ParResult p = resolvePartial(a, Q, info, {});
    ASSERT_TRUE(p.fixed) << "trial " << t << " ratio " << p.ratio << " Ps " << p.success_rate;
    EXPECT_EQ(p.subset, (std::vector<int>{0, 1, 3, 4, 5, 6, 8, 9})) << "trial " << t;
    std::vector<int> dropped = p.dropped;  // the doubtful two go first, in either order
    std::sort(dropped.begin(), dropped.end());
    EXPECT_EQ(dropped, (std::vector<int>{2, 7})) << "trial " << t;
    Eigen::VectorXd expect(8);
    expect << truth[0], truth[1], truth[3], truth[4], truth[5], truth[6], truth[8], truth[9];
    recovered += p.fixed && p.fixed_amb == expect;
  }
  EXPECT_EQ(recovered, trials);
}

TEST(AmbiguityResolution, PartialDropsLargeVarianceAmbiguities) {
  for (DropOrder order : {DropOrder::kScore, DropOrder::kSuccessRate}) {
    std::mt19937 rng(43);
    int ok = 0;
    const int trials = 30;
    for (int t = 0; t < trials; ++t) {
      DdModel m = simulateDdModel(9, 5, 1.0, false, rng);
      Eigen::MatrixXd Q = m.Q / 30.0;
      // Two freshly reset ambiguities (after a slip): a wide, uncorrelated prior.
      for (int k : {1, 5}) {
        Q.row(k).setZero();
        Q.col(k).setZero();
        Q(k, k) = 25.0;
      }
      const Eigen::VectorXd truth = randomIntegers(9, rng);
      const Eigen::VectorXd a = drawFloat(truth, Q, rng);
      std::vector<AmbiguityInfo> info = infoFor(m);
      info[1].arc_epochs = info[5].arc_epochs = 1;
      ParOptions opt;
      opt.order = order;
      const ParResult p = resolvePartial(a, Q, info, opt);
      ASSERT_TRUE(p.fixed);
      EXPECT_EQ(p.subset, (std::vector<int>{0, 2, 3, 4, 6, 7, 8}));
      EXPECT_GE(p.success_rate, opt.min_success_rate);
      Eigen::VectorXd expect(7);
      expect << truth[0], truth[2], truth[3], truth[4], truth[6], truth[7], truth[8];
      ok += p.fixed_amb == expect;
    }
    EXPECT_EQ(ok, trials) << "order " << static_cast<int>(order);
  }
}

TEST(AmbiguityResolution, PartialKeepsMinimumAndRejectsBadInput) {
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(6, 6) * 0.3;  // too weak to fix anything
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(6, 0.4);
  const ParResult p = resolvePartial(a, Q, {}, {});
  EXPECT_FALSE(p.fixed);
  EXPECT_EQ(p.subset.size(), 4u);
  EXPECT_EQ(p.dropped.size(), 2u);
  EXPECT_FALSE(resolvePartial(a, Eigen::MatrixXd::Identity(5, 5), {}, {}).fixed);
  EXPECT_FALSE(resolvePartial(Eigen::VectorXd(), Eigen::MatrixXd(), {}, {}).fixed);
  // A NaN ambiguity is dropped up front and the rest still fixes.
  Eigen::VectorXd b = Eigen::VectorXd::Constant(6, 2.02);
  b[3] = NAN;
  const ParResult q = resolvePartial(b, Eigen::MatrixXd::Identity(6, 6) * 0.002, {}, {});
  EXPECT_TRUE(q.fixed);
  EXPECT_EQ(q.dropped, std::vector<int>{3});
  EXPECT_EQ(q.fixed_amb, Eigen::VectorXd::Constant(5, 2.0));
}

TEST(AmbiguityResolution, WideLaneFirstFixesWhereDirectL1Fails) {
  // Medium baseline: 2 cm of double-difference ionosphere left to the float solution, 20 s of
  // dual-frequency data. The wide lanes are strong, N1 alone is not, N1 | wide lanes is.
  std::mt19937 rng(51);
  int wl_first_all = 0, wl_first_wrong = 0, direct_full = 0, direct_wrong = 0;
  double direct_count = 0, wl_first_count = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    const DdModel m = simulateDdModel(8, 20, 1.0, true, rng, 0.02);
    const Eigen::VectorXd n1 = randomIntegers(8, rng);
    const Eigen::VectorXd n2 = n1 - randomIntegers(8, rng).unaryExpr([](double v) {
      return std::fmod(v, 20.0);
    });
    Eigen::VectorXd truth(16);
    truth << n1, n2;
    const Eigen::VectorXd x = drawFloat(truth, m.Q, rng);
    const std::vector<AmbiguityInfo> info = infoFor(m);
    // Direct L1: LAMBDA on N1 alone with its marginal covariance, partial fixing allowed.
    const ParResult direct = resolvePartial(x.head(8), m.Q.topLeftCorner(8, 8), info, {});
    if (direct.fixed) {
      direct_count += static_cast<double>(direct.subset.size());
      direct_full += direct.subset.size() == 8;
      direct_wrong += direct.fixed_amb != Eigen::VectorXd(n1(direct.subset));
    }
    const WideLaneFirstResult w = resolveWideLaneFirst(x.head(8), x.tail(8), m.Q, info, {});
    if (w.wide_lane.fixed && w.l1.fixed) {
      wl_first_count += static_cast<double>(w.both_fixed.size());
      wl_first_all += w.both_fixed.size() == 8;
      const Eigen::VectorXd e1 = n1(w.both_fixed), e2 = n2(w.both_fixed);
      wl_first_wrong += !(w.n1_fixed == e1 && w.n2_fixed == e2);
      // Conditioning on the wide lanes is what makes N1 fixable.
      EXPECT_GT(bootstrapSuccessRate(w.Q_l1_conditioned), 0.99);
      EXPECT_LT(bootstrapSuccessRate(Eigen::MatrixXd(m.Q.topLeftCorner(8, 8))), 0.95);
    }
  }
  EXPECT_GE(wl_first_all, trials * 9 / 10);
  EXPECT_EQ(wl_first_wrong, 0);
  EXPECT_LE(direct_full, trials / 10) << "direct L1 should not fix the full set";
  EXPECT_LT(direct_count, 0.6 * wl_first_count) << direct_count << " vs " << wl_first_count;
  EXPECT_EQ(direct_wrong, 0);
}

TEST(AmbiguityResolution, ConditionOnFixed) {
  Eigen::Matrix3d Q;
  Q << 4, 2, 1, 2, 3, 0.5, 1, 0.5, 2;
  const Eigen::Vector3d x(1.0, 2.0, 3.0);
  std::vector<int> rest;
  Eigen::VectorXd xr;
  Eigen::MatrixXd Qr;
  Eigen::VectorXd v(1);
  v << 1.5;
  ASSERT_TRUE(conditionOnFixed(x, Q, {1}, v, rest, xr, Qr));
  EXPECT_EQ(rest, (std::vector<int>{0, 2}));
  EXPECT_NEAR(xr[0], 1.0 - 2.0 / 3.0 * 0.5, 1e-12);
  EXPECT_NEAR(xr[1], 3.0 - 0.5 / 3.0 * 0.5, 1e-12);
  EXPECT_NEAR(Qr(0, 0), 4 - 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(Qr(0, 1), 1 - 1.0 / 3.0, 1e-12);
  EXPECT_FALSE(conditionOnFixed(x, Q, {5}, v, rest, xr, Qr));
}

/// Phase-only fixed solution of a small DD geometry: residuals of y = G b + lambda N + e.
Eigen::VectorXd fixedResiduals(const Eigen::MatrixXd& G, const Eigen::VectorXd& y,
                               const Eigen::VectorXd& n_fixed) {
  const Eigen::VectorXd yc = y - kLambda1 * n_fixed;
  const Eigen::VectorXd b = G.colPivHouseholderQr().solve(yc);
  return yc - G * b;
}

TEST(AmbiguityResolution, ValidationRejectsWrongInteger) {
  std::mt19937 rng(61);
  std::normal_distribution<double> g;
  const double sigma = 0.004;
  int accepted_right = 0, accepted_wrong = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    Eigen::MatrixXd G(8, 3);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d u(g(rng), g(rng), std::abs(g(rng)) + 0.3);
      G.row(i) = u.normalized().transpose();
    }
    const Eigen::Vector3d b(g(rng) * 100, g(rng) * 100, g(rng) * 10);
    const Eigen::VectorXd n = randomIntegers(8, rng);
    Eigen::VectorXd y = G * b + kLambda1 * n;
    for (int i = 0; i < 8; ++i) y[i] += sigma * g(rng);
    const Eigen::VectorXd sig = Eigen::VectorXd::Constant(8, sigma);
    const ResidualValidationOptions opt{.alpha = 1e-3, .dof = 5};
    accepted_right += validateFixedResiduals(fixedResiduals(G, y, n), sig, opt).accepted;
    Eigen::VectorXd wrong = n;
    wrong[t % 8] += (t % 2) ? 1 : -1;
    const ResidualValidation v = validateFixedResiduals(fixedResiduals(G, y, wrong), sig, opt);
    accepted_wrong += v.accepted;
    EXPECT_GT(v.chi2, v.chi2_bound);
  }
  EXPECT_GE(accepted_right, trials - 5);  // false rejections at about 2 alpha
  EXPECT_EQ(accepted_wrong, 0);
}

TEST(AmbiguityResolution, ValidationRejectsBadInput) {
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(3, 0.001);
  EXPECT_TRUE(validateFixedResiduals(r, Eigen::VectorXd::Constant(3, 0.003)).accepted);
  EXPECT_FALSE(validateFixedResiduals(r, Eigen::VectorXd::Constant(3, 0.0)).accepted);
  EXPECT_FALSE(validateFixedResiduals(r, Eigen::VectorXd::Constant(2, 0.003)).accepted);
  EXPECT_FALSE(validateFixedResiduals(Eigen::VectorXd(), Eigen::VectorXd()).accepted);
  Eigen::VectorXd one_outlier = r;
  one_outlier[1] = 0.02;  // 6.7 sigma: chi2 = 44.7 > chi2_0.999(3) = 16.3
  const ResidualValidation v = validateFixedResiduals(one_outlier, Eigen::VectorXd::Constant(3, 0.003));
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.worst, 1);
}

}  // namespace
}  // namespace canyon::gnss
