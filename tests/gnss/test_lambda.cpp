// LAMBDA decorrelation and MLAMBDA search against brute-force enumeration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "gnss/lambda.h"

namespace canyon::gnss {
namespace {

double sqNorm(const Eigen::VectorXd& z, const Eigen::VectorXd& a, const Eigen::MatrixXd& Qinv) {
  const Eigen::VectorXd e = z - a;
  return e.dot(Qinv * e);
}

struct Best2 {
  Eigen::VectorXd z1, z2;
  double f1 = INFINITY, f2 = INFINITY;
  long visited = 0;
};

/// Sequential conditional rounding (bootstrapping) in the original order, conditional means from
/// Schur complements: two integer vectors whose norms bound the second-best norm from above,
/// computed independently of lambda.cpp.
double upperBoundSecondBest(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q) {
  const Eigen::MatrixXd Qinv = Q.inverse();
  const auto n = a.size();
  Eigen::VectorXd z(n);
  double last_cond_mean = a[0];
  for (Eigen::Index i = 0; i < n; ++i) {
    double mean = a[i];  // E[a_i | a_0..i-1 = z_0..i-1]
    if (i > 0) {
      const Eigen::MatrixXd Q11 = Q.topLeftCorner(i, i);
      const Eigen::RowVectorXd q21 = Q.row(i).head(i);
      mean += q21 * Q11.ldlt().solve(z.head(i) - a.head(i));
    }
    z[i] = std::round(mean);
    last_cond_mean = mean;
  }
  Eigen::VectorXd z2 = z;
  z2[n - 1] += (last_cond_mean > z[n - 1]) ? 1.0 : -1.0;
  return std::max(sqNorm(z, a, Qinv), sqNorm(z2, a, Qinv));
}

/// Every integer vector in the box |z_i - a_i| <= sqrt(R Q_ii) that contains the ellipsoid
/// F(z) <= R. R bounds the second-best norm from above: the larger norm of any two distinct
/// integer vectors does (`known`, recomputed here, and the bootstrapped pair). Returns false if
/// the box has more than max_points points.
bool bruteForce(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q, Best2& out,
                const Eigen::MatrixXd& known = {}, double max_points = 2e6) {
  const auto n = a.size();
  const Eigen::MatrixXd Qinv = Q.inverse();
  double R = upperBoundSecondBest(a, Q);
  if (known.cols() >= 2 && known.col(0) != known.col(1))
    R = std::min(R, std::max(sqNorm(known.col(0), a, Qinv), sqNorm(known.col(1), a, Qinv)));
  R *= 1 + 1e-9;
  Eigen::VectorXd lo(n), hi(n);
  double points = 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = std::sqrt(R * Q(i, i));
    lo[i] = std::ceil(a[i] - w);
    hi[i] = std::floor(a[i] + w);
    points *= hi[i] - lo[i] + 1;
  }
  if (points > max_points) return false;
  Eigen::VectorXd z = lo;
  while (true) {
    const double f = sqNorm(z, a, Qinv);
    ++out.visited;
    if (f < out.f1) {
      out.f2 = out.f1;
      out.z2 = out.z1;
      out.f1 = f;
      out.z1 = z;
    } else if (f < out.f2) {
      out.f2 = f;
      out.z2 = z;
    }
    Eigen::Index i = 0;
    while (i < n && z[i] >= hi[i]) {
      z[i] = lo[i];
      ++i;
    }
    if (i == n) break;
    z[i] += 1;
  }
  return true;
}

Eigen::MatrixXd randomOrthogonal(int n, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = g(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
}

/// Eigenvalues log-spaced in [lmin, lmax], random eigenvectors.
Eigen::MatrixXd randomCovariance(int n, double lmin, double lmax, std::mt19937& rng) {
  const Eigen::MatrixXd U = randomOrthogonal(n, rng);
  Eigen::VectorXd lam(n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) lam[i] = lmin * std::pow(lmax / lmin, u(rng));
  lam[0] = lmin;
  lam[n - 1] = lmax;
  Eigen::MatrixXd Q = U * lam.asDiagonal() * U.transpose();
  return 0.5 * (Q + Q.transpose());
}

double conditionNumber(const Eigen::MatrixXd& Q) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q);
  return es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
}

void expectMatchesBruteForce(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                             std::vector<int>& compared) {
  const LambdaResult r = lambdaSearch(a, Q, 2);
  ASSERT_TRUE(r.ok) << toString(r.status);
  Best2 bf;
  if (!bruteForce(a, Q, bf, r.candidates)) return;
  ASSERT_EQ(r.candidates.cols(), 2);
  EXPECT_EQ(r.candidates.col(0), bf.z1) << "a = " << a.transpose() << "\nQ =\n" << Q;
  EXPECT_EQ(r.candidates.col(1), bf.z2) << "a = " << a.transpose() << "\nQ =\n" << Q;
  EXPECT_NEAR(r.sq_norms[0], bf.f1, 1e-7 * std::max(1.0, bf.f1));
  EXPECT_NEAR(r.sq_norms[1], bf.f2, 1e-7 * std::max(1.0, bf.f2));
  ++compared[static_cast<size_t>(a.size())];
}

TEST(Lambda, TeunissenThreeDimensionalExample) {
  Eigen::Vector3d a(5.45, 3.10, 2.97);
  Eigen::Matrix3d Q;
  Q << 6.290, 5.978, 0.544, 5.978, 6.292, 2.340, 0.544, 2.340, 6.288;
  Best2 bf;
  ASSERT_TRUE(bruteForce(a, Q, bf));
  const LambdaResult r = lambdaSearch(a, Q, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.candidates.col(0), bf.z1);
  EXPECT_EQ(r.candidates.col(1), bf.z2);
  EXPECT_NEAR(r.sq_norms[0], bf.f1, 1e-9);
  EXPECT_NEAR(r.sq_norms[1], bf.f2, 1e-9);
  // Published answer (Teunissen 1995, de Jonge & Tiberius 1996): best [5, 3, 4], F = 0.2183.
  EXPECT_EQ(bf.z1, Eigen::Vector3d(5, 3, 4));
  EXPECT_NEAR(bf.f1, 0.2183, 1e-3);
  // The transformed covariance is far better conditioned than Q.
  const Eigen::MatrixXd Qz = r.Z.transpose() * Q * r.Z;
  EXPECT_LT(conditionNumber(Qz), conditionNumber(Q) / 10.0);
}

TEST(Lambda, MatchesBruteForceWellConditioned) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ua(-20.0, 20.0);
  std::vector<int> compared(7, 0);  // per dimension
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;  // 2..6
    const Eigen::MatrixXd Q = randomCovariance(n, 0.05, 0.5, rng);
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i) a[i] = ua(rng);
    expectMatchesBruteForce(a, Q, compared);
  }
  for (int n = 2; n <= 6; ++n) EXPECT_GE(compared[static_cast<size_t>(n)], 55) << "n = " << n;
}

TEST(Lambda, MatchesBruteForceIllConditioned) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> ua(-50.0, 50.0);
  std::vector<int> compared(7, 0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double lmin = (n <= 4) ? 1e-5 : 1e-3;  // keep the brute-force box enumerable
    const Eigen::MatrixXd Q = randomCovariance(n, lmin, n <= 4 ? 4.0 : 1.0, rng);
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i) a[i] = ua(rng);
    expectMatchesBruteForce(a, Q, compared);
  }
  // Boxes too large to enumerate are skipped; enough of every dimension remain.
  for (int n = 2; n <= 6; ++n) EXPECT_GE(compared[static_cast<size_t>(n)], 15) << "n = " << n;
}

TEST(Lambda, ZIsUnimodularAndDecorrelates) {
  std::mt19937 rng(99);
  int reduced = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const int n = 2 + trial % 12;
    const Eigen::MatrixXd Q = randomCovariance(n, 1e-4, 10.0, rng);
    const Decorrelation d = decorrelate(Q);
    ASSERT_TRUE(d.ok);
    EXPECT_EQ(d.Z, d.Z.array().round().matrix());
    EXPECT_EQ(d.Zinv, d.Zinv.array().round().matrix());
    EXPECT_NEAR(std::abs(d.Z.fullPivLu().determinant()), 1.0, 1e-6);
    EXPECT_TRUE((d.Z * d.Zinv).isIdentity(1e-12));
    // Q_z = L^T D L with the transformed covariance.
    const Eigen::MatrixXd Qz = d.Z.transpose() * Q * d.Z;
    const Eigen::MatrixXd rebuilt = d.L.transpose() * d.D.asDiagonal() * d.L;
    EXPECT_LT((Qz - rebuilt).norm(), 1e-9 * Qz.norm());
    // Reduction properties: size-reduced L and ordered conditional variances.
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i < n; ++i) EXPECT_LE(std::abs(d.L(i, j)), 0.5 + 1e-9);
    for (int k = 0; k + 1 < n; ++k)
      EXPECT_GE(d.D[k] + d.L(k + 1, k) * d.L(k + 1, k) * d.D[k + 1], d.D[k + 1] * (1 - 1e-9));
    if (conditionNumber(Qz) < conditionNumber(Q)) ++reduced;
  }
  // LLL-type reduction does not promise a smaller condition number in every case, but for
  // strongly correlated covariances it is the rule.
  EXPECT_GE(reduced, trials * 9 / 10);
}

TEST(Lambda, LtdlFactorisation) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd Q = randomCovariance(7, 0.01, 3.0, rng);
  Eigen::MatrixXd L;
  Eigen::VectorXd D;
  ASSERT_TRUE(ltdl(Q, L, D));
  EXPECT_TRUE(L.diagonal().isOnes(0));
  EXPECT_TRUE(L.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0));
  EXPECT_LT((L.transpose() * D.asDiagonal() * L - Q).norm(), 1e-12 * Q.norm());
  // D[n-1] is the unconditional variance of the last element.
  EXPECT_DOUBLE_EQ(D[6], Q(6, 6));
}

TEST(Lambda, MoreCandidatesAreSortedAndDistinct) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd Q = randomCovariance(4, 0.01, 1.0, rng);
  const Eigen::Vector4d a(1.3, -2.7, 0.45, 8.9);
  const LambdaResult r = lambdaSearch(a, Q, 10);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.candidates.cols(), 10);
  const Eigen::MatrixXd Qinv = Q.inverse();
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(r.sq_norms[i], sqNorm(r.candidates.col(i), a, Qinv), 1e-8);
    if (i > 0) {
      EXPECT_LE(r.sq_norms[i - 1], r.sq_norms[i]);
    }
    for (int j = 0; j < i; ++j) EXPECT_NE(r.candidates.col(i), r.candidates.col(j));
  }
}

TEST(Lambda, LargeAmbiguitiesKeepPrecision) {
  std::mt19937 rng(8);
  const Eigen::MatrixXd Q = randomCovariance(5, 1e-3, 1.0, rng);
  Eigen::VectorXd a(5);
  a << 0.2, -0.4, 0.1, 0.3, -0.05;
  const LambdaResult small = lambdaSearch(a, Q, 2);
  const Eigen::VectorXd offset = Eigen::VectorXd::Constant(5, 123456789.0);
  const LambdaResult big = lambdaSearch(a + offset, Q, 2);
  ASSERT_TRUE(small.ok && big.ok);
  EXPECT_EQ(big.candidates.col(0), small.candidates.col(0) + offset);
  EXPECT_EQ(big.candidates.col(1), small.candidates.col(1) + offset);
  EXPECT_NEAR(big.sq_norms[1], small.sq_norms[1], 1e-4);  // a itself is quantised at 1e-8
}

TEST(Lambda, BadInputNeverAborts) {
  const Eigen::Vector2d a(0.2, 0.3);
  Eigen::Matrix2d notPd;
  notPd << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, -1
  EXPECT_EQ(lambdaSearch(a, notPd).status, LambdaStatus::kNotPositiveDefinite);
  EXPECT_FALSE(lambdaSearch(a, notPd).ok);
  Eigen::Matrix2d singular;
  singular << 1.0, 1.0, 1.0, 1.0;
  EXPECT_EQ(lambdaSearch(a, singular).status, LambdaStatus::kNotPositiveDefinite);
  EXPECT_EQ(lambdaSearch(a, Eigen::Matrix2d::Zero()).status, LambdaStatus::kNotPositiveDefinite);
  Eigen::Matrix2d nan = Eigen::Matrix2d::Identity();
  nan(0, 1) = NAN;
  EXPECT_EQ(lambdaSearch(a, nan).status, LambdaStatus::kBadInput);
  EXPECT_EQ(lambdaSearch(Eigen::Vector2d(NAN, 0), Eigen::Matrix2d::Identity()).status,
            LambdaStatus::kBadInput);
  EXPECT_EQ(lambdaSearch(a, Eigen::Matrix3d::Identity()).status, LambdaStatus::kBadInput);
  EXPECT_EQ(lambdaSearch(Eigen::VectorXd(), Eigen::MatrixXd()).status, LambdaStatus::kBadInput);
  EXPECT_EQ(lambdaSearch(a, Eigen::Matrix2d::Identity(), 0).status, LambdaStatus::kBadInput);
}

TEST(Lambda, SearchIsBounded) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd Q = randomCovariance(12, 1.0, 100.0, rng);  // poor, wide float solution
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(12, 0.5);
  const LambdaResult r = lambdaSearch(a, Q, 50, 200);
  EXPECT_EQ(r.status, LambdaStatus::kSearchLimit);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.candidates.cols(), r.sq_norms.size());
}

TEST(Lambda, OneDimensional) {
  Eigen::VectorXd a(1);
  a << 2.7;
  Eigen::MatrixXd Q(1, 1);
  Q << 0.04;
  const LambdaResult r = lambdaSearch(a, Q, 3);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.candidates(0, 0), 3.0);
  EXPECT_EQ(r.candidates(0, 1), 2.0);
  EXPECT_EQ(r.candidates(0, 2), 4.0);
  EXPECT_NEAR(r.sq_norms[0], 0.09 / 0.04, 1e-12);
}

}  // namespace
}  // namespace canyon::gnss
