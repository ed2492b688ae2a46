#include "estimator/block_cholesky.h"

#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>

namespace canyon::estimator {

bool BlockCholesky::compute(const Eigen::MatrixXd& A, const std::vector<int>& starts, const Eigen::VectorXd& shift) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n) throw std::invalid_argument("BlockCholesky: matrix is not square");
  if (shift.size() != 0 && shift.size() != n) throw std::invalid_argument("BlockCholesky: shift has the wrong size");
  starts_ = starts;
  if (starts_.empty() || starts_.back() != n) starts_.push_back(n);
  if (starts_.front() != 0) throw std::invalid_argument("BlockCholesky: the first supernode must start at 0");
  for (std::size_t i = 1; i < starts_.size(); ++i)
    if (starts_[i] <= starts_[i - 1]) throw std::invalid_argument("BlockCholesky: supernode starts must ascend");
  k_ = static_cast<int>(starts_.size()) - 1;

  // Pattern of A's lower triangle, then the fill-in of the elimination: block column k makes
  // (i, j) non-zero wherever (i, k) and (j, k) are.
  nz_.assign(static_cast<std::size_t>(k_ * k_), 0);
  std::vector<char> in_a(static_cast<std::size_t>(k_ * k_), 0);
  for (int i = 0; i < k_; ++i)
    for (int j = 0; j <= i; ++j)
      in_a[static_cast<std::size_t>(i * k_ + j)] = nz_[static_cast<std::size_t>(i * k_ + j)] =
          i == j || (A.block(start(i), start(j), size(i), size(j)).array() != 0.0).any();
  for (int k = 0; k < k_; ++k)
    for (int i = k + 1; i < k_; ++i)
      if (nz(i, k))
        for (int j = k + 1; j <= i; ++j)
          if (nz(j, k)) nz_[static_cast<std::size_t>(i * k_ + j)] = 1;
  // Only the blocks the factor uses: A's where it has them, zeros where elimination fills in. The
  // rest of L_ (the upper triangle, the blocks that stay zero) is never read; not copying it
  // halves the memory traffic of a window whose states couple to their neighbours only.
  L_.resize(n, n);
  for (int i = 0; i < k_; ++i)
    for (int j = 0; j <= i; ++j) {
      if (!nz(i, j)) continue;
      auto Lij = L_.block(start(i), start(j), size(i), size(j));
      if (in_a[static_cast<std::size_t>(i * k_ + j)])
        Lij = A.block(start(i), start(j), size(i), size(j));
      else
        Lij.setZero();
    }
  if (shift.size() != 0) L_.diagonal() += shift;

  for (int k = 0; k < k_; ++k) {
    auto Lkk = L_.block(start(k), start(k), size(k), size(k));
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(Lkk);  // in place: the lower triangle becomes L_kk
    if (llt.info() != Eigen::Success) return false;
    // L_ik = A_ik L_kk^-T
    for (int i = k + 1; i < k_; ++i)
      if (nz(i, k)) {
        auto Lik = L_.block(start(i), start(k), size(i), size(k));
        Lkk.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(Lik);
      }
    // A_ij -= L_ik L_jk^T for the trailing blocks
    for (int i = k + 1; i < k_; ++i) {
      if (!nz(i, k)) continue;
      const auto Lik = L_.block(start(i), start(k), size(i), size(k));
      for (int j = k + 1; j <= i; ++j)
        if (nz(j, k))
          L_.block(start(i), start(j), size(i), size(j)).noalias() -=
              Lik * L_.block(start(j), start(k), size(j), size(k)).transpose();
    }
  }
  return true;
}

void BlockCholesky::solveInPlace(Eigen::MatrixXd& X) const {
  // L y = b, block rows top down
  for (int k = 0; k < k_; ++k) {
    auto Xk = X.middleRows(start(k), size(k));
    for (int j = 0; j < k; ++j)
      if (nz(k, j)) Xk.noalias() -= L_.block(start(k), start(j), size(k), size(j)) * X.middleRows(start(j), size(j));
    L_.block(start(k), start(k), size(k), size(k)).triangularView<Eigen::Lower>().solveInPlace(Xk);
  }
  // L^T x = y, bottom up
  for (int k = k_ - 1; k >= 0; --k) {
    auto Xk = X.middleRows(start(k), size(k));
    for (int i = k + 1; i < k_; ++i)
      if (nz(i, k))
        Xk.noalias() -= L_.block(start(i), start(k), size(i), size(k)).transpose() * X.middleRows(start(i), size(i));
    L_.block(start(k), start(k), size(k), size(k)).triangularView<Eigen::Lower>().transpose().solveInPlace(Xk);
  }
}

Eigen::MatrixXd BlockCholesky::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd X = B;
  solveInPlace(X);
  return X;
}

Eigen::VectorXd BlockCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::MatrixXd X = b;
  solveInPlace(X);
  return X.col(0);
}

int BlockCholesky::nonZeroBlocks() const {
  int c = 0;
  for (int i = 0; i < k_; ++i)
    for (int j = 0; j <= i; ++j) c += nz(i, j);
  return c;
}

}  // namespace canyon::estimator
