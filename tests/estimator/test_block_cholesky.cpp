#include "estimator/block_cholesky.h"

#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

using canyon::estimator::BlockCholesky;

namespace {

// A random symmetric positive definite matrix with the window's pattern: `states` blocks of size
// `s` joined to their neighbours, and a dense border of size m that touches every state.
Eigen::MatrixXd windowLike(int states, int s, int m, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = states * s + m;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4 * n, n);
  int row = 0;
  for (int k = 0; k < states; ++k) {
    // a factor between state k and k+1 (or k alone at the end), touching the border too
    for (int r = 0; r < 2 * s; ++r, ++row) {
      for (int c = 0; c < s; ++c) J(row, k * s + c) = N(rng);
      if (k + 1 < states)
        for (int c = 0; c < s; ++c) J(row, (k + 1) * s + c) = N(rng);
      for (int c = 0; c < m; ++c) J(row, states * s + c) = 0.3 * N(rng);
    }
  }
  for (int c = 0; c < m; ++c, ++row) J(row, states * s + c) = 1.0;
  return J.transpose() * J + 1e-3 * Eigen::MatrixXd::Identity(n, n);
}

std::vector<int> starts(int states, int s) {
  std::vector<int> v;
  for (int k = 0; k <= states; ++k) v.push_back(k * s);
  return v;
}

}  // namespace

// The solve equals a dense Cholesky solve, for a vector and a matrix right-hand side.
TEST(BlockCholesky, SolvesLikeDenseCholesky) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd A = windowLike(10, 16, 5, rng);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 4);
  BlockCholesky chol;
  ASSERT_TRUE(chol.compute(A, starts(10, 16)));
  const Eigen::LLT<Eigen::MatrixXd> dense(A);
  EXPECT_LT((chol.solve(B) - dense.solve(B)).norm(), 1e-9 * dense.solve(B).norm());
  const Eigen::VectorXd b = B.col(0);
  EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-9 * b.norm());
  // with a diagonal shift (the solver's damping), A itself untouched
  const Eigen::VectorXd shift = Eigen::VectorXd::LinSpaced(A.rows(), 0.5, 3.0);
  ASSERT_TRUE(chol.compute(A, starts(10, 16), shift));
  const Eigen::MatrixXd As = A + Eigen::MatrixXd(shift.asDiagonal());
  EXPECT_LT((As * chol.solve(b) - b).norm(), 1e-9 * b.norm());
  EXPECT_THROW(chol.compute(A, starts(10, 16), Eigen::VectorXd::Ones(3)), std::invalid_argument);
}

// Ordered states first, border last, L has the pattern of A: the tridiagonal, the border row and
// the diagonal, 10 + 9 + 10 + 1 blocks of the 66 of a dense factor of 11 supernodes.
TEST(BlockCholesky, KeepsTheWindowPatternWithoutFillIn) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd A = windowLike(10, 16, 5, rng);
  BlockCholesky chol;
  ASSERT_TRUE(chol.compute(A, starts(10, 16)));
  EXPECT_EQ(chol.nonZeroBlocks(), 30);
  ASSERT_TRUE(chol.compute(A, {0}));  // one supernode: dense
  EXPECT_EQ(chol.nonZeroBlocks(), 1);
}

// With the border first, elimination fills every block; the answer is still right.
TEST(BlockCholesky, AnyOrderIsCorrectWithFillIn) {
  std::mt19937 rng(7);
  const Eigen::MatrixXd W = windowLike(6, 4, 3, rng);
  const int n = static_cast<int>(W.rows());
  std::vector<int> border_first(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) border_first[static_cast<std::size_t>(i)] = (i + n - 3) % n;
  const Eigen::MatrixXd A = W(border_first, border_first);
  ASSERT_LT((A.topLeftCorner(3, 3) - W.bottomRightCorner(3, 3)).norm(), 1e-12);
  std::vector<int> st{0, 3};
  for (int k = 1; k < 6; ++k) st.push_back(3 + 4 * k);
  BlockCholesky chol;
  ASSERT_TRUE(chol.compute(A, st));
  EXPECT_EQ(chol.nonZeroBlocks(), 7 * 8 / 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-9 * b.norm());
}

// Only the lower triangle is read; an indefinite matrix is refused, a bad partition is an error.
TEST(BlockCholesky, ReadsTheLowerTriangleRefusesIndefiniteAndBadStarts) {
  std::mt19937 rng(9);
  const Eigen::MatrixXd A = windowLike(3, 4, 2, rng);
  Eigen::MatrixXd lower = A.triangularView<Eigen::Lower>();
  BlockCholesky chol;
  ASSERT_TRUE(chol.compute(lower, starts(3, 4)));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-9);
  Eigen::MatrixXd bad = A;
  bad(13, 13) = -1.0;  // in the border block
  EXPECT_FALSE(chol.compute(bad, starts(3, 4)));
  EXPECT_THROW(chol.compute(A, {1, 4}), std::invalid_argument);
  EXPECT_THROW(chol.compute(A, {0, 4, 4}), std::invalid_argument);
  EXPECT_THROW(chol.compute(Eigen::MatrixXd::Identity(3, 4), {0}), std::invalid_argument);
}
