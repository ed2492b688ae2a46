// The dense window solver and the shared linearization against Ceres on the same problems.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "estimator/linearization.h"
#include "estimator/marginalization.h"
#include "estimator/window_solver.h"

using namespace canyon::estimator;

namespace {

// r = |x - anchor| - range : nonlinear in the 3D point x.
struct RangeFactor {
  Eigen::Vector3d anchor;
  double range;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    const T dx = x[0] - T(anchor(0)), dy = x[1] - T(anchor(1)), dz = x[2] - T(anchor(2));
    r[0] = ceres::sqrt(dx * dx + dy * dy + dz * dz) - T(range);
    return true;
  }
};

// r = R(q) v - u (3 residuals) with q an Eigen quaternion (x, y, z, w), plus the point: a
// direction measured in a rotated frame from the point towards an anchor.
struct BearingFactor {
  Eigen::Vector3d anchor, u;
  template <typename T>
  bool operator()(const T* q, const T* x, T* r) const {
    const T qw[4] = {q[3], q[0], q[1], q[2]};  // ceres::QuaternionRotatePoint wants w first
    T v[3] = {T(anchor(0)) - x[0], T(anchor(1)) - x[1], T(anchor(2)) - x[2]};
    const T n = ceres::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (T& c : v) c /= n;
    T rv[3];
    ceres::UnitQuaternionRotatePoint(qw, v, rv);
    for (int i = 0; i < 3; ++i) r[i] = T(10.0) * (rv[i] - T(u(i)));
    return true;
  }
};

struct Scene {
  ceres::EigenQuaternionManifold quat;
  double x[3] = {3.0, -2.0, 1.0};          // start far from the truth
  double q[4] = {0.0, 0.0, 0.0, 1.0};
  Eigen::Vector3d x_true{0.4, 0.7, -0.2};
  Eigen::Quaterniond q_true{Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized())};

  void build(ceres::Problem& p, bool with_outlier) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 0.01);
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    p.AddParameterBlock(q, 4, &quat);
    for (int i = 0; i < 12; ++i) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng));
      double range = (a - x_true).norm() + n(rng);
      if (with_outlier && i == 3) range += 25.0;
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<RangeFactor, 1, 3>(new RangeFactor{a, range}),
                         new ceres::HuberLoss(0.05), x);
      const Eigen::Vector3d dir = q_true * (a - x_true).normalized();
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<BearingFactor, 3, 4, 3>(new BearingFactor{a, dir}), nullptr, q, x);
    }
  }
};

ceres::Problem::Options problemOptions() {
  ceres::Problem::Options o;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}

double ceresSolve(ceres::Problem& p) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 200;
  ceres::Solver::Summary s;
  ceres::Solve(so, &p, &s);
  return s.final_cost;
}

}  // namespace

// From a start several metres and 40 degrees away, with a Huber loss on an outlying range, the
// dense solver reaches Ceres' minimum: same point, same attitude, same cost.
TEST(DenseWindowSolver, ReachesCeresMinimumWithManifoldAndLoss) {
  Scene a, b;
  ceres::Problem pa(problemOptions()), pb(problemOptions());
  a.build(pa, true);
  b.build(pb, true);
  const double ceres_cost = ceresSolve(pa);
  DenseSolverOptions o;
  o.max_iterations = 100;
  o.function_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  const DenseSolverSummary sum = DenseWindowSolver().solve(pb, {{b.x}, {b.q}}, o);
  EXPECT_TRUE(sum.converged);
  EXPECT_LT(sum.final_cost, sum.initial_cost);
  EXPECT_NEAR(sum.final_cost, ceres_cost, 1e-9 * std::max(1.0, ceres_cost));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.x[i], a.x[i], 1e-6);
  const Eigen::Quaterniond qa(a.q[3], a.q[0], a.q[1], a.q[2]), qb(b.q[3], b.q[0], b.q[1], b.q[2]);
  EXPECT_LT(qa.angularDistance(qb), 1e-6);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(b.x) - b.x_true).norm(), 0.05);  // the outlier is down-weighted
}

// The kept normal matrix is the information matrix at the solution, as informationMatrix() builds it.
TEST(DenseWindowSolver, KeepsTheInformationMatrixOfTheSolution) {
  Scene s;
  ceres::Problem p(problemOptions());
  s.build(p, false);
  DenseWindowSolver solver;
  DenseSolverOptions o;
  o.max_iterations = 100;
  solver.solve(p, {{s.x, s.q}}, o);
  const Eigen::MatrixXd H = informationMatrix(p, {s.x, s.q});
  ASSERT_EQ(solver.information().rows(), 6);
  EXPECT_LT((solver.information() - H).norm(), 1e-6 * H.norm());
}

// Taking an outlier out of a solved problem and adding a new block, then re-solving from the kept
// linearization, reaches the same minimum as a solve from scratch, with one linearization fewer.
TEST(DenseWindowSolver, ReusedLinearizationAfterRemovingAnOutlierReachesTheSameMinimum) {
  auto outlier = [](Scene& s) {
    return new ceres::AutoDiffCostFunction<RangeFactor, 1, 3>(new RangeFactor{Eigen::Vector3d(5, 5, 5), (Eigen::Vector3d(5, 5, 5) - s.x_true).norm() + 3.0});
  };
  auto extra = [](Scene& s) {
    return new ceres::AutoDiffCostFunction<RangeFactor, 1, 3>(new RangeFactor{Eigen::Vector3d(-8, 2, 4), (Eigen::Vector3d(-8, 2, 4) - s.x_true).norm()});
  };
  DenseSolverOptions o;
  o.max_iterations = 100;
  o.function_tolerance = 1e-12;
  Scene a, b;
  ceres::Problem pa(problemOptions()), pb(problemOptions());
  a.build(pa, false);
  b.build(pb, false);
  const auto ida = pa.AddResidualBlock(outlier(a), nullptr, a.x);
  const auto idb = pb.AddResidualBlock(outlier(b), nullptr, b.x);
  DenseWindowSolver warm, cold;
  warm.solve(pa, {{a.x, a.q}}, o);
  cold.solve(pb, {{b.x, b.q}}, o);

  warm.removeResidualBlock(pa, ida);
  warm.addedResidualBlock(pa, pa.AddResidualBlock(extra(a), nullptr, a.x));
  pb.RemoveResidualBlock(idb);
  pb.AddResidualBlock(extra(b), nullptr, b.x);
  o.reuse_linearization = true;
  const DenseSolverSummary sw = warm.solve(pa, {{a.x, a.q}}, o);
  o.reuse_linearization = false;
  const DenseSolverSummary sc = cold.solve(pb, {{b.x, b.q}}, o);
  EXPECT_TRUE(sw.converged);
  EXPECT_EQ(sw.linearizations, sc.linearizations - 1);
  EXPECT_NEAR(sw.final_cost, sc.final_cost, 1e-9 * std::max(1.0, sc.final_cost));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.x[i], b.x[i], 1e-6);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(a.x) - a.x_true).norm(), 0.02);
  const Eigen::MatrixXd H = informationMatrix(pa, {a.x, a.q});
  EXPECT_LT((warm.information() - H).norm(), 1e-3 * H.norm());
}

// accumulate() against Ceres' own evaluation: without a loss, H = J^T J and g = J^T r with J the
// tangent-space Jacobian that Problem::Evaluate returns; the cost is Ceres' cost.
TEST(Linearization, MatchesCeresJacobianInTangentSpace) {
  Scene s;
  ceres::Problem p(problemOptions());
  s.build(p, false);
  // Only the loss-free bearing blocks (Ceres' Evaluate ignores the IRLS weighting).
  std::vector<ceres::ResidualBlockId> all, bearings;
  p.GetResidualBlocks(&all);
  for (auto id : all)
    if (p.GetCostFunctionForResidualBlock(id)->num_residuals() == 3) bearings.push_back(id);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {s.x, s.q};
  eo.residual_blocks = bearings;
  double cost = 0.0;
  std::vector<double> r;
  ceres::CRSMatrix crs;
  p.Evaluate(eo, &cost, &r, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[static_cast<std::size_t>(i)]; k < crs.rows[static_cast<std::size_t>(i) + 1]; ++k)
      J(i, crs.cols[static_cast<std::size_t>(k)]) = crs.values[static_cast<std::size_t>(k)];
  const Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));

  BlockLayout layout;
  layout.add(p, s.x);
  layout.add(p, s.q);
  ASSERT_EQ(layout.tangentSize(), 6);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6, 6);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(6);
  const double c = accumulate(p, bearings, layout, H, g);
  EXPECT_NEAR(c, cost, 1e-12 * std::max(1.0, cost));
  EXPECT_LT((H - J.transpose() * J).norm(), 1e-9 * std::max(1.0, H.norm()));
  EXPECT_LT((g - J.transpose() * rv).norm(), 1e-9 * std::max(1.0, g.norm()));
  EXPECT_NEAR(evaluateCost(p, bearings), cost, 1e-12 * std::max(1.0, cost));
}

// updateLinearization() takes a block out of (and puts one into) a kept H and g with the very
// bits of the old way, a zeroed scratch matrix accumulated and subtracted, and keeps H symmetric.
TEST(Linearization, UpdateTakesOutABlockBitForBit) {
  Scene s;
  ceres::Problem p(problemOptions());
  s.build(p, false);
  std::vector<ceres::ResidualBlockId> all;
  p.GetResidualBlocks(&all);
  BlockLayout layout;
  layout.add(p, s.x);
  layout.add(p, s.q);
  const int n = layout.tangentSize();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  accumulate(p, all, layout, H, g);
  for (auto id : all) {  // every kind of block: the range (one run) and the bearing (two runs)
    Eigen::MatrixXd Hb = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd gb = Eigen::VectorXd::Zero(n);
    const double cb = accumulate(p, {id}, layout, Hb, gb);
    Eigen::MatrixXd Hu = H;
    Eigen::VectorXd gu = g;
    const double cu = updateLinearization(residualTerms(p, {id}), layout, -1.0, Hu, gu);
    EXPECT_EQ(cu, cb);
    EXPECT_TRUE((Hu.array() == (H - Hb).array()).all());
    EXPECT_TRUE((gu.array() == (g - gb).array()).all());
    EXPECT_TRUE((Hu.array() == Hu.transpose().array()).all());
    updateLinearization(residualTerms(p, {id}), layout, 1.0, Hu, gu);
    EXPECT_TRUE((Hu.array() == (H - Hb + Hb).array()).all());
    EXPECT_LT((Hu - H).norm(), 1e-12 * H.norm());
  }
}

// A robust loss enters as the IRLS weight rho'(s): H = rho' J^T J for a single residual block.
TEST(Linearization, RobustLossWeightsTheBlock) {
  double x[1] = {3.0};
  ceres::Problem p;
  struct Line {
    bool operator()(const double* x, double* r) const {
      r[0] = 2.0 * x[0] - 1.0;
      return true;
    }
  };
  const auto id = p.AddResidualBlock(new ceres::NumericDiffCostFunction<Line, ceres::CENTRAL, 1, 1>(new Line), new ceres::HuberLoss(1.0), x);
  BlockLayout layout;
  layout.add(p, x);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, 1);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(1);
  const double cost = accumulate(p, {id}, layout, H, g);
  const double r = 5.0, s = r * r, rho1 = 1.0 / std::sqrt(s);  // Huber(1): rho(s) = 2 sqrt(s) - 1
  EXPECT_NEAR(cost, 0.5 * (2.0 * std::sqrt(s) - 1.0), 1e-9);
  EXPECT_NEAR(H(0, 0), rho1 * 4.0, 1e-6);
  EXPECT_NEAR(g(0), rho1 * 2.0 * r, 1e-6);
}
