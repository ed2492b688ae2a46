#pragma once
// Cholesky factorization A = L L^T of a symmetric positive definite matrix that is stored densely
// but is sparse at the level of a few large blocks ("supernodes").
//
// The sliding window's normal matrix is such a matrix. Ordered as [state_0, ..., state_N-1,
// ambiguities], with 16 tangent coordinates per inertial state, it is block tridiagonal in the
// states (preintegration, clock and bias random walk join neighbours only) with a dense border
// (the ambiguities and the marginalization prior):
//     | S0 X        B0 |
//     | X  S1 X     B1 |
//     |    X  S2 .. B2 |
//     | B0 B1 B2 .. C  |
// Right-looking block Cholesky fills in only where an earlier block column has two non-zero
// blocks, so with this order L keeps the same pattern, and the factorization costs
// O(N s^3 + N s^2 m + m^3) (s state size, m border size) instead of O(n^3 / 3). At ten states
// that is about ten times fewer operations than a dense factorization.
//
// The pattern is read from A itself (a block is structurally zero if all its entries are exactly
// zero), so any order is correct; the order only decides the speed. One supernode spanning the
// whole matrix is a plain dense Cholesky.
#include <vector>

#include <Eigen/Core>

namespace canyon::estimator {

class BlockCholesky {
 public:
  /// Factorizes A + diag(shift) (no shift if empty), whose supernodes start at `starts`
  /// (ascending, starts[0] == 0; the last one ends at A.rows()). Only the lower triangle of A is
  /// read. Returns false if the matrix is not positive definite (a diagonal block fails to
  /// factor); the factor is then unusable.
  bool compute(const Eigen::MatrixXd& A, const std::vector<int>& starts, const Eigen::VectorXd& shift = {});

  /// X = A^-1 B, after a successful compute().
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  /// Number of non-zero blocks in the lower triangle of L (diagonal included), for tests.
  int nonZeroBlocks() const;

 private:
  bool nz(int i, int j) const { return nz_[static_cast<std::size_t>(i * k_ + j)] != 0; }
  int size(int i) const { return starts_[static_cast<std::size_t>(i) + 1] - starts_[static_cast<std::size_t>(i)]; }
  int start(int i) const { return starts_[static_cast<std::size_t>(i)]; }
  void solveInPlace(Eigen::MatrixXd& X) const;

  Eigen::MatrixXd L_;        ///< lower triangle: the factor; upper triangle: not used
  std::vector<int> starts_;  ///< supernode offsets and, last, the matrix size
  std::vector<char> nz_;     ///< k_ x k_, row-major: block (i, j) of L is structurally non-zero
  int k_ = 0;                ///< number of supernodes
};

}  // namespace canyon::estimator
