#include <gtest/gtest.h>

#include <random>

#include <ceres/ceres.h>

#include "estimator/marginalization.h"

using namespace canyon::estimator;

namespace {

// r = sqrt(w) (a^T x + b^T y - z) : a linear measurement between two 2-vectors.
struct LinearFactor {
  Eigen::Vector2d a, b;
  double z, w;
  template <typename T>
  bool operator()(const T* x, const T* y, T* r) const {
    r[0] = T(std::sqrt(w)) * (T(a(0)) * x[0] + T(a(1)) * x[1] + T(b(0)) * y[0] + T(b(1)) * y[1] - T(z));
    return true;
  }
};

struct PriorFactor {
  Eigen::Vector2d mu;
  double w;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = T(std::sqrt(w)) * (x[0] - T(mu(0)));
    r[1] = T(std::sqrt(w)) * (x[1] - T(mu(1)));
    return true;
  }
};

ceres::Problem::Options opts() {
  ceres::Problem::Options o;
  o.enable_fast_removal = true;
  return o;
}

void solve(ceres::Problem& p) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary s;
  ceres::Solve(so, &p, &s);
}

// The chain x0 - x1 - x2 with a prior on x0, solved in full and as a window from which x0 is
// marginalized (after a perturbation `shift_x0` of x0's linearization point, and of x1's by
// `shift_x1`, which a linear problem must not notice): (x1, x2) and their covariance both ways.
struct ChainSolutions {
  Eigen::Vector4d full, window;
  Eigen::Matrix4d cov_full, cov_window;
};

ChainSolutions solveChainBothWays(const PriorFactor& prior, const std::vector<LinearFactor>& f01,
                                  const std::vector<LinearFactor>& f12, const Eigen::Vector2d& shift_x0,
                                  const Eigen::Vector2d& shift_x1) {
  auto build = [&](ceres::Problem& p, double* x0, double* x1, double* x2) {
    p.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorFactor, 2, 2>(new PriorFactor(prior)), nullptr, x0);
    for (auto& f : f01) p.AddResidualBlock(new ceres::AutoDiffCostFunction<LinearFactor, 1, 2, 2>(new LinearFactor(f)), nullptr, x0, x1);
    for (auto& f : f12) p.AddResidualBlock(new ceres::AutoDiffCostFunction<LinearFactor, 1, 2, 2>(new LinearFactor(f)), nullptr, x1, x2);
  };
  ChainSolutions out;
  double a0[2] = {0, 0}, a1[2] = {0, 0}, a2[2] = {0, 0};
  ceres::Problem full(opts());
  build(full, a0, a1, a2);
  solve(full);
  out.full << a1[0], a1[1], a2[0], a2[1];
  out.cov_full = informationMatrix(full, {a0, a1, a2}).inverse().bottomRightCorner(4, 4);

  double b0[2] = {0, 0}, b1[2] = {0, 0}, b2[2] = {0, 0};
  ceres::Problem win(opts());
  build(win, b0, b1, b2);
  solve(win);
  b0[0] += shift_x0(0), b0[1] += shift_x0(1), b1[0] += shift_x1(0), b1[1] += shift_x1(1);
  EXPECT_NE(marginalize(win, {b0}), nullptr);
  EXPECT_EQ(win.NumParameterBlocks(), 2);
  solve(win);
  out.window << b1[0], b1[1], b2[0], b2[1];
  out.cov_window = informationMatrix(win, {b1, b2}).inverse();
  return out;
}

}  // namespace

// On a linear Gaussian chain x0 - x1 - x2, marginalizing x0 must leave the same estimate and
// covariance of (x1, x2) as solving the full problem, whatever the linearization point.
TEST(Marginalization, LinearChainMatchesFullSolution) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  std::vector<LinearFactor> f01, f12;
  for (int i = 0; i < 3; ++i) {
    f01.push_back({{n(rng), n(rng)}, {n(rng), n(rng)}, n(rng), 2.0});
    f12.push_back({{n(rng), n(rng)}, {n(rng), n(rng)}, n(rng), 1.5});
  }
  const ChainSolutions s = solveChainBothWays({{1, 2}, 4.0}, f01, f12, {0.3, 0.0}, {0.0, -0.2});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.window(i), s.full(i), 1e-6) << i;
  EXPECT_LT((s.cov_window - s.cov_full).cwiseAbs().maxCoeff(), 1e-9);
}

// Units mix in a window: attitudes the IMU holds to microradians (information 1e12) next to
// positions the code knows to a metre (information 1). Marginalizing must keep the weak
// directions: a truncation relative to the largest pivot of the unscaled matrix dropped them, and
// the window then drifted along them to wherever its remaining code pointed.
TEST(Marginalization, BadlyScaledChainKeepsItsWeakDirections) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  // Coordinate 0 of every block is stiff (coefficients 1e6), coordinate 1 is weak.
  auto linear = [&] { return LinearFactor{{1e6 * n(rng), n(rng)}, {1e6 * n(rng), n(rng)}, n(rng), 1.0}; };
  std::vector<LinearFactor> f01, f12;
  for (int i = 0; i < 3; ++i) f01.push_back(linear()), f12.push_back(linear());
  const ChainSolutions s = solveChainBothWays({{1, 2}, 1.0}, f01, f12, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.window(i), s.full(i), 1e-6 * (1.0 + std::abs(s.full(i)))) << i;
    // each variance to 1e-6 of itself: they span twelve decades
    EXPECT_NEAR(s.cov_window(i, i), s.cov_full(i, i), 1e-6 * s.cov_full(i, i)) << i;
  }
}

// The prior's analytic Jacobian agrees with central differences, including on a manifold block.
// At the linearization point it is exact; away from it the manifold part is first order (the
// Jacobian of Minus is taken as the inverse of PlusJacobian), so a small offset must still agree
// closely.
TEST(Marginalization, PriorJacobianMatchesNumeric) {
  auto* manifold = new ceres::EigenQuaternionManifold;
  double q[4] = {0.1, 0.2, 0.3, 0.927};
  Eigen::Map<Eigen::Quaterniond>(q).normalize();
  const Eigen::VectorXd x0q = Eigen::Map<Eigen::VectorXd>(q, 4);
  double v[2] = {1.0, -1.0};
  std::vector<MarginalizationPrior::Block> blocks{{q, 4, 3, manifold, x0q}, {v, 2, 2, nullptr, Eigen::Vector2d(0.5, 0.5)}};
  const Eigen::MatrixXd J0 = Eigen::MatrixXd::Random(5, 5);
  const Eigen::VectorXd r0 = Eigen::VectorXd::Random(5);
  MarginalizationPrior prior(blocks, J0, r0);
  std::vector<const ceres::Manifold*> manifolds{manifold, nullptr};
  ceres::NumericDiffOptions nopts;
  ceres::GradientChecker checker(&prior, &manifolds, nopts);
  ceres::GradientChecker::ProbeResults results;
  double q_eval[4];
  std::copy(q, q + 4, q_eval);
  double* params[2] = {q_eval, v};
  EXPECT_TRUE(checker.Probe(params, 1e-6, &results)) << results.error_log;
  // 0.01 rad away from the linearization point.
  const double d[3] = {0.006, -0.005, 0.006};
  manifold->Plus(q, d, q_eval);
  EXPECT_TRUE(checker.Probe(params, 5e-2, &results)) << results.error_log;
  delete manifold;
}
