#pragma once
// Schur-complement marginalization for a sliding window over a ceres::Problem.
//
// Removing parameter blocks x_m from the window without losing their information: linearize every
// residual block that touches x_m at the current estimate, stack them into
//     H = J^T J,  g = J^T r        over [x_m, x_k]   (x_k: the other blocks those residuals touch)
// and eliminate x_m by the Schur complement
//     H* = H_kk - H_km H_mm^-1 H_mk,   g* = g_k - H_km H_mm^-1 g_m.
// The result is a Gaussian prior on x_k, written as a residual so that it enters the next solves:
//     r(x_k) = r0 + J0 (x_k [-] x_k0),   J0 = D^(1/2) L^T P,   r0 = D^(-1/2) L^-1 P g*,   H* = P^T L D L^T P,
// where [-] is the manifold Minus at the linearization point x_k0 (first-estimate Jacobians: J0
// stays fixed, as in sliding-window filters, which keeps the prior consistent).
// Jacobians are taken in the tangent space of each block (Manifold::PlusJacobian); the prior's
// Jacobian of x [-] x0 is exact for ceres::EigenQuaternionManifold (rtk-ins attitudes), first order
// for other manifolds. Robust losses
// are applied as Ceres' Corrector would, to first order (scaling by sqrt(rho')).
//
// Reference: Sibley et al., "Sliding window filter with application to planetary landing", JFR
// 2010; Leutenegger et al., "Keyframe-based visual-inertial odometry using nonlinear optimization",
// IJRR 2015.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

namespace canyon::estimator {

/// The linear prior left by a marginalization; a ceres::CostFunction over the kept blocks.
class MarginalizationPrior : public ceres::CostFunction {
 public:
  struct Block {
    double* address;            ///< the parameter block in the problem
    int ambient_size;
    int tangent_size;
    const ceres::Manifold* manifold;  ///< nullptr: Euclidean
    Eigen::VectorXd x0;         ///< linearization point
  };

  MarginalizationPrior(std::vector<Block> blocks, Eigen::MatrixXd J0, Eigen::VectorXd r0);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const std::vector<Block>& blocks() const { return blocks_; }
  std::vector<double*> parameterBlocks() const;
  /// Moves the linearization point of a Euclidean block by d: after x += d the prior's residual is
  /// what it was (RtkEstimator::translateWindow). Returns false if `address` is not one of its blocks.
  bool shiftBlock(const double* address, const Eigen::VectorXd& d);

 private:
  std::vector<Block> blocks_;
  Eigen::MatrixXd J0_;  ///< rows = tangent size of the prior, cols = total tangent size
  Eigen::VectorXd r0_;
};

/// Marginalizes `drop` out of `problem`: removes every residual block touching them and the blocks
/// themselves, and adds the resulting prior (returned, owned by the problem) on the remaining
/// connected blocks. Returns nullptr if nothing was connected (blocks simply removed).
/// The problem must have been created with enable_fast_removal for reasonable speed.
/// Eigenvalues of H* below `eps` (relative to the largest) are treated as unobservable directions.
const MarginalizationPrior* marginalize(ceres::Problem& problem, const std::vector<double*>& drop,
                                        double eps = 1e-10);

/// Information matrix H = J^T J of all residuals touching `blocks`, in tangent coordinates, in the
/// order given (for covariance of ambiguities etc.). Blocks not listed are held fixed (conditioning),
/// so pass every block whose uncertainty matters.
Eigen::MatrixXd informationMatrix(ceres::Problem& problem, const std::vector<double*>& blocks);

}  // namespace canyon::estimator
