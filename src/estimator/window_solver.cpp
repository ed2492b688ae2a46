#include "estimator/window_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace canyon::estimator {
namespace {

// x <- x [+] dx for every block of the layout; returns false if a manifold refuses the step.
bool applyStep(const BlockLayout& layout, const Eigen::VectorXd& dx, std::vector<double>& scratch) {
  for (double* p : layout.blocks()) {
    const BlockLayout::Block& b = *layout.find(p);
    if (b.manifold) {
      scratch.resize(static_cast<std::size_t>(b.ambient));
      if (!b.manifold->Plus(p, dx.data() + b.offset, scratch.data())) return false;
      std::copy(scratch.begin(), scratch.end(), p);
    } else {
      for (int i = 0; i < b.ambient; ++i) p[i] += dx(b.offset + i);
    }
  }
  return true;
}

void save(const BlockLayout& layout, std::vector<double>& x) {
  x.clear();
  for (double* p : layout.blocks()) x.insert(x.end(), p, p + layout.find(p)->ambient);
}

void restore(const BlockLayout& layout, const std::vector<double>& x) {
  std::size_t at = 0;
  for (double* p : layout.blocks()) {
    const int n = layout.find(p)->ambient;
    std::copy(x.begin() + static_cast<std::ptrdiff_t>(at), x.begin() + static_cast<std::ptrdiff_t>(at) + n, p);
    at += static_cast<std::size_t>(n);
  }
}

}  // namespace

DenseSolverSummary DenseWindowSolver::solve(ceres::Problem& problem, const std::vector<std::vector<double*>>& groups,
                                            const DenseSolverOptions& opt) {
  DenseSolverSummary sum;
  const std::vector<double*> previous_blocks = layout_.blocks();
  layout_ = BlockLayout();
  starts_.clear();
  auto addGroup = [&](const std::vector<double*>& blocks) {
    const int at = layout_.tangentSize();
    for (double* p : blocks)
      if (!problem.IsParameterBlockConstant(p)) layout_.add(problem, p);
    if (layout_.tangentSize() > at) starts_.push_back(at);
  };
  for (const auto& g : groups) addGroup(g);
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  addGroup(all);
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  const std::vector<ResidualTerm> residuals = residualTerms(problem, ids);
  const int n = layout_.tangentSize();

  auto linearize = [&] {
    ++sum.linearizations;
    H_.setZero(n, n);
    g_.setZero(n);
    return accumulate(residuals, layout_, H_, g_);
  };
  const bool warm = opt.reuse_linearization && kept_ && layout_.blocks() == previous_blocks;
  double cost = warm ? kept_cost_ : linearize();
  sum.initial_cost = sum.final_cost = cost;
  // From here on H_ and g_ are the linearization at the current parameter values: a rejected
  // step is undone, an accepted one is followed by a new linearization or ends the solve.
  kept_ = n > 0 && std::isfinite(cost);
  if (!kept_) return sum;

  double lambda = opt.initial_lambda;
  std::vector<double> x_saved, scratch;
  Eigen::MatrixXd A;
  BlockCholesky llt;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  for (int it = 0; it < opt.max_iterations; ++it) {
    const Eigen::VectorXd damping = lambda * H_.diagonal().cwiseMax(1e-6).cwiseMin(1e32);
    // The damped matrix is positive definite unless a direction carries no information at all,
    // and then the pivoted (dense, unblocked, several times slower) LDLT takes over.
    Eigen::VectorXd dx;
    if (llt.compute(H_, starts_, damping)) {
      dx = -llt.solve(g_);
    } else {
      A = H_;
      A.diagonal() += damping;
      ldlt.compute(A);
      dx = -ldlt.solve(g_);
    }
    ++sum.iterations;
    if (!dx.allFinite()) {
      lambda *= 10.0;
      continue;
    }
    save(layout_, x_saved);
    const Eigen::Map<const Eigen::VectorXd> x(x_saved.data(), static_cast<Eigen::Index>(x_saved.size()));
    const bool small_step = dx.norm() <= opt.parameter_tolerance * (x.norm() + opt.parameter_tolerance);
    const double new_cost = applyStep(layout_, dx, scratch) ? evaluateCost(residuals) : HUGE_VAL;
    if (!(new_cost <= cost)) {  // also NaN
      restore(layout_, x_saved);
      if (small_step) {
        sum.converged = true;
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e16) break;
      continue;
    }
    const double decrease = (cost - new_cost) / std::max(cost, 1e-300);
    cost = new_cost;
    lambda = std::max(lambda / 10.0, 1e-12);
    // A converged step is tiny: the linearization before it stands for the solution, with its
    // gradient moved to the new point to first order, g <- g + H dx.
    if (decrease < opt.function_tolerance || small_step) {
      sum.converged = true;
      g_.noalias() += H_ * dx;
      break;
    }
    cost = linearize();
  }
  sum.final_cost = kept_cost_ = cost;
  return sum;
}

void DenseWindowSolver::removeResidualBlock(ceres::Problem& problem, ceres::ResidualBlockId id) {
  if (kept_) kept_cost_ -= updateLinearization(residualTerms(problem, {id}), layout_, -1.0, H_, g_);
  problem.RemoveResidualBlock(id);
}

void DenseWindowSolver::addedResidualBlock(const ceres::Problem& problem, ceres::ResidualBlockId id) {
  if (kept_) kept_cost_ += updateLinearization(residualTerms(problem, {id}), layout_, 1.0, H_, g_);
}

}  // namespace canyon::estimator
