#pragma once
// Levenberg-Marquardt on a ceres::Problem with a dense normal matrix, for the sliding window.
//
// The window is small (160 tangent coordinates for ten inertial states, plus the ambiguities);
// its marginalization prior and its DD phase factors couple the ambiguities with each other and
// with the states, so its normal matrix is kept dense. Ceres' sparse normal Cholesky rebuilds the
// symbolic structure of J^T J on every Solve and factors a
// dense matrix coefficient by coefficient; on the Septentrio set that is 80 % of its 5 ms per
// solve. Here each iteration is one dense linearization (estimator/linearization.h) and one
// Cholesky factorization of the damped system
//     (H + lambda D) dx = -g,   D = diag(H) clamped to [1e-6, 1e32] (as Ceres' LM),
// followed by x <- x [+] dx on each block's manifold; a step that does not lower the cost is
// undone and lambda grows tenfold, an accepted one shrinks it. The factorization works on the
// groups of blocks the caller names (one per window state, one for the ambiguities) as supernodes
// and skips the blocks that are zero (estimator/block_cholesky.h): the states only touch their
// neighbours, so that is several times faster than a dense Cholesky at ten states. It stops when the relative cost
// decrease falls below function_tolerance or |dx| below parameter_tolerance (|x| + tolerance).
// The factors, losses and manifolds are the problem's own, so `rtk.solver=ceres` runs the same
// window through ceres::Solve for comparison (tests/estimator/test_window_solver.cpp).
//
// The normal matrix of the final linearization is kept: it is the information matrix that
// ambiguity resolution needs, so the window is not linearized a second time for it. It also lets
// the outlier rounds re-solve without a new linearization: taking one residual block out of a
// solved window subtracts its share from H and g (reuse_linearization).
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "estimator/block_cholesky.h"
#include "estimator/linearization.h"

namespace canyon::estimator {

struct DenseSolverOptions {
  int max_iterations = 10;
  double initial_lambda = 1e-8;  ///< Ceres' initial trust region radius 1e8, inverted
  double function_tolerance = 1e-8;
  /// Relative to |x|, as Ceres': with ECEF positions in x (|x| about 2e7 for ten states) any step
  /// under about 0.2 in norm (metres, half-radians, cycles) ends the solve. Most rtk-ins solves
  /// end that way. An absolute test that iterates to convergence was measured: 1.75x the time,
  /// and a worse forty-seed canyon mean (docs/rtk_ins.md, "Session 9"); with session 14's
  /// marginalization fix an absolute 1 mm stop gives the same eighty-seed means. So it stays.
  double parameter_tolerance = 1e-8;
  /// Start from the linearization kept by the last solve, updated by removeResidualBlock() and
  /// addedResidualBlock(), instead of linearizing again. Only for a problem that changed in no
  /// other way since (an outlier taken out of a solved window); ignored if the blocks differ.
  bool reuse_linearization = false;
};

struct DenseSolverSummary {
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;       ///< linear solves
  int linearizations = 0;   ///< of the whole window (none at the start of a reused one)
  bool converged = false;   ///< stopped by a tolerance, not by max_iterations or a failure
};

class DenseWindowSolver {
 public:
  /// Solves for every non-constant parameter block of `problem`. `groups` lists blocks to place
  /// first in the layout, group after group (e.g. one per window state, then the ambiguities);
  /// each group is one supernode of the factorization, and the blocks in no group follow as one
  /// more. The order and the grouping change the speed, not the solution.
  DenseSolverSummary solve(ceres::Problem& problem, const std::vector<std::vector<double*>>& groups,
                           const DenseSolverOptions& opt);

  /// Removes a residual block from the problem and its share from the kept linearization.
  void removeResidualBlock(ceres::Problem& problem, ceres::ResidualBlockId id);
  /// Adds the share of a residual block just added to the problem to the kept linearization.
  void addedResidualBlock(const ceres::Problem& problem, ceres::ResidualBlockId id);

  /// H = J^T J at the last linearization of the last solve, in the layout's tangent coordinates.
  const Eigen::MatrixXd& information() const { return H_; }
  const BlockLayout& layout() const { return layout_; }
  /// Offsets of the groups (supernodes) in the layout, for BlockCholesky.
  const std::vector<int>& groupStarts() const { return starts_; }

 private:
  BlockLayout layout_;
  std::vector<int> starts_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_;
  bool kept_ = false;  ///< H_ and g_ are the linearization at the parameters' current values
  double kept_cost_ = 0.0;  ///< and this is the cost there
};

}  // namespace canyon::estimator
