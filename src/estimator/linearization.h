#pragma once
// Dense linearization of residual blocks of a ceres::Problem, shared by the window solver, the
// covariance of ambiguity resolution and marginalization.
//
// For residual blocks r_i(x) with robust loss rho_i, at the current parameter values:
//     H = sum_i w_i J_i^T J_i,   g = sum_i w_i J_i^T r_i,   cost = 1/2 sum_i rho_i(|r_i|^2)
// with J_i = dr_i/dx in the tangent space of each block (ambient Jacobian times
// Manifold::PlusJacobian) and w_i = rho_i'(|r_i|^2), the first-order robust correction (iteratively
// reweighted least squares; w = 1 without a loss). Blocks outside the layout are held constant.
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

namespace canyon::estimator {

/// Where each parameter block sits in the tangent vector x = [dx_0; dx_1; ...].
class BlockLayout {
 public:
  struct Block {
    int offset = 0;  ///< in the tangent vector
    int ambient = 0;
    int tangent = 0;
    const ceres::Manifold* manifold = nullptr;  ///< nullptr: Euclidean
  };

  /// Appends a block (ignored if already present); returns its offset.
  int add(const ceres::Problem& problem, double* block);
  const Block* find(const double* block) const;
  int tangentSize() const { return size_; }
  const std::vector<double*>& blocks() const { return order_; }

 private:
  std::unordered_map<const double*, Block> map_;
  std::vector<double*> order_;
  int size_ = 0;
};

/// The residual blocks that touch any of `blocks`, each once, in the problem's own order. Not in
/// pointer order: heap addresses differ from run to run, and so would the floating-point sums
/// (and, in a street canyon, every decision that follows from them).
std::vector<ceres::ResidualBlockId> residualBlocksTouching(const ceres::Problem& problem,
                                                           const std::vector<double*>& blocks);

/// A residual block with what its evaluation needs, looked up in the problem once: the solver
/// linearizes the same blocks several times per solve, and Ceres' lookups per block cost 5 % of
/// an rtk-ins run.
struct ResidualTerm {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  ///< nullptr: squared loss
  std::vector<double*> params;
};
std::vector<ResidualTerm> residualTerms(const ceres::Problem& problem,
                                        const std::vector<ceres::ResidualBlockId>& residual_blocks);

/// Adds the residual blocks' H and g (sized to the layout) and returns their cost. A residual block
/// whose evaluation fails is skipped. H must be symmetric on entry: the sums go to its lower
/// triangle, which is then copied to the upper one.
double accumulate(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& residual_blocks,
                  const BlockLayout& layout, Eigen::MatrixXd& H, Eigen::VectorXd& g);

/// Cost 1/2 sum rho(|r|^2) of the residual blocks; +inf if one fails to evaluate.
double evaluateCost(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& residual_blocks);

/// The same for residual terms looked up beforehand (valid while the problem keeps those blocks).
double accumulate(const std::vector<ResidualTerm>& terms, const BlockLayout& layout, Eigen::MatrixXd& H,
                  Eigen::VectorXd& g);
double evaluateCost(const std::vector<ResidualTerm>& terms);

/// Adds (sign +1) or takes out (sign -1) the share of a few residual terms in a symmetric H and g,
/// writing both triangles of only the blocks they touch, and returns their cost. The result is
/// the bits accumulate() would give through a zeroed matrix added or subtracted, without its
/// n x n scratch and triangle copy: an outlier round changes one DD of a window of hundreds.
double updateLinearization(const std::vector<ResidualTerm>& terms, const BlockLayout& layout, double sign,
                           Eigen::MatrixXd& H, Eigen::VectorXd& g);

}  // namespace canyon::estimator
