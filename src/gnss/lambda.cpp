#include "gnss/lambda.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace canyon::gnss {
namespace {

/// Integer Gauss transformation Z_ij = I - mu e_i e_j^T (i > j), mu = round(L[i,j]):
/// L <- L Z_ij (column j minus mu column i, rows i..n-1), Z <- Z Z_ij, Zinv <- Z_ij^-1 Zinv.
/// While reducing, r.Zinv holds the transpose of Z^-1 so that every update is a column update.
void gaussTransform(Decorrelation& r, int i, int j) {
  const double mu = std::round(r.L(i, j));
  if (mu == 0.0) return;
  const int n = static_cast<int>(r.L.rows());
  r.L.col(j).tail(n - i) -= mu * r.L.col(i).tail(n - i);
  r.Z.col(j) -= mu * r.Z.col(i);
  r.Zinv.col(i) += mu * r.Zinv.col(j);  // row i of Z^-1 += mu row j
}

/// Swap of k and k+1 (Teunissen 1995; de Jonge & Tiberius 1996, eqs. in lambda.h).
void permute(Decorrelation& r, int k, double del) {
  const int n = static_cast<int>(r.L.rows());
  const double c = r.L(k + 1, k);
  const double eta = r.D[k] / del;
  const double lam = r.D[k + 1] * c / del;
  r.D[k] = eta * r.D[k + 1];
  r.D[k + 1] = del;
  for (int j = 0; j < k; ++j) {  // rows k, k+1 of the columns before k
    const double a = r.L(k, j), b = r.L(k + 1, j);
    r.L(k, j) = -c * a + b;
    r.L(k + 1, j) = eta * a + lam * b;
  }
  r.L(k + 1, k) = lam;
  if (k + 2 < n) r.L.col(k).tail(n - k - 2).swap(r.L.col(k + 1).tail(n - k - 2));
  r.Z.col(k).swap(r.Z.col(k + 1));
  r.Zinv.col(k).swap(r.Zinv.col(k + 1));  // rows of Z^-1
  ++r.permutations;
}

bool allFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

const char* toString(LambdaStatus s) {
  switch (s) {
    case LambdaStatus::kOk: return "ok";
    case LambdaStatus::kBadInput: return "bad input";
    case LambdaStatus::kNotPositiveDefinite: return "covariance not positive definite";
    case LambdaStatus::kSearchLimit: return "search node limit reached";
  }
  return "?";
}

bool ltdl(const Eigen::MatrixXd& Q, Eigen::MatrixXd& L, Eigen::VectorXd& D, double rel_tol) {
  const auto n = Q.rows();
  if (n == 0 || Q.cols() != n || !allFinite(Q)) return false;
  const double scale = Q.diagonal().cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return false;
  Eigen::MatrixXd A = Q;  // only its lower triangle is used and updated
  Eigen::VectorXd l(n);
  L.setZero(n, n);
  D.resize(n);
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    const double d = A(k, k);
    if (!(d > rel_tol * scale) || !std::isfinite(d)) return false;
    D[k] = d;
    for (Eigen::Index j = 0; j < k; ++j) L(k, j) = l[j] = A(k, j) / d;
    L(k, k) = 1.0;
    for (Eigen::Index j = 0; j < k; ++j) {
      const double dl = d * l[j];
      for (Eigen::Index i = j; i < k; ++i) A(i, j) -= dl * l[i];
    }
  }
  return true;
}

Decorrelation decorrelate(const Eigen::MatrixXd& Q, int max_steps) {
  Decorrelation r;
  const auto n = Q.rows();
  if (!ltdl(Q, r.L, r.D)) return r;
  r.Z.setIdentity(n, n);
  r.Zinv.setIdentity(n, n);
  // Permute only on a clear decrease, so that rounding cannot make the loop cycle.
  constexpr double kDelta = 1.0 - 1e-10;
  int k = static_cast<int>(n) - 2;
  while (k >= 0) {
    gaussTransform(r, k + 1, k);  // lazy: only the entry the swap test needs
    const double del = r.D[k] + r.L(k + 1, k) * r.L(k + 1, k) * r.D[k + 1];
    if (del < kDelta * r.D[k + 1] && r.permutations < max_steps) {
      permute(r, k, del);
      k = std::min(k + 1, static_cast<int>(n) - 2);  // symmetric pivoting: step back one
    } else {
      for (int i = k + 2; i < n; ++i) gaussTransform(r, i, k);  // finish column k
      --k;
    }
  }
  r.Zinv.transposeInPlace();
  r.ok = r.D.allFinite() && (r.D.array() > 0.0).all();
  return r;
}

LambdaStatus mlambdaSearch(const Eigen::VectorXd& zhat, const Eigen::MatrixXd& L,
                           const Eigen::VectorXd& D, int m, long max_nodes,
                           Eigen::MatrixXd& candidates, Eigen::VectorXd& sq_norms) {
  const int n = static_cast<int>(zhat.size());
  if (n == 0 || m < 1 || L.rows() != n || L.cols() != n || D.size() != n)
    return LambdaStatus::kBadInput;
  const double inf = std::numeric_limits<double>::infinity();
  auto sgn = [](double v) { return v <= 0.0 ? -1.0 : 1.0; };

  Eigen::VectorXd dist(n), zb(n), z(n), step(n);
  std::vector<std::pair<double, Eigen::VectorXd>> found;  // (norm, z), at most m
  found.reserve(static_cast<size_t>(m));
  double maxdist = inf;
  LambdaStatus status = LambdaStatus::kOk;

  int k = n - 1;
  dist[k] = 0.0;
  zb[k] = zhat[k];
  z[k] = std::round(zb[k]);
  double y = zb[k] - z[k];
  step[k] = sgn(y);
  long nodes = 0;
  while (true) {
    if (++nodes > max_nodes) {
      status = LambdaStatus::kSearchLimit;
      break;
    }
    const double newdist = dist[k] + y * y / D[k];
    if (newdist < maxdist) {
      if (k != 0) {  // descend: conditional estimate of the next level
        --k;
        dist[k] = newdist;
        double s = 0.0;
        for (int j = k + 1; j < n; ++j) s += L(j, k) * (z[j] - zb[j]);
        zb[k] = zhat[k] + s;
        z[k] = std::round(zb[k]);
        y = zb[k] - z[k];
        step[k] = sgn(y);
      } else {  // a full integer vector inside the ellipsoid
        if (static_cast<int>(found.size()) < m) {
          found.emplace_back(newdist, z);
        } else {
          auto worst = std::max_element(found.begin(), found.end(),
                                        [](const auto& a, const auto& b) { return a.first < b.first; });
          *worst = {newdist, z};
        }
        if (static_cast<int>(found.size()) == m) {
          maxdist = std::max_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
                      return a.first < b.first;
                    })->first;
        }
        z[0] += step[0];  // next integer at level 0, zig-zag
        y = zb[0] - z[0];
        step[0] = -step[0] - sgn(step[0]);
      }
    } else {  // outside: go up one level and take its next integer
      if (k == n - 1) break;
      ++k;
      z[k] += step[k];
      y = zb[k] - z[k];
      step[k] = -step[k] - sgn(step[k]);
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const auto cnt = static_cast<Eigen::Index>(found.size());
  candidates.resize(n, cnt);
  sq_norms.resize(cnt);
  for (Eigen::Index i = 0; i < cnt; ++i) {
    candidates.col(i) = found[static_cast<size_t>(i)].second;
    sq_norms[i] = found[static_cast<size_t>(i)].first;
  }
  if (status == LambdaStatus::kOk && cnt < m) status = LambdaStatus::kSearchLimit;
  return status;
}

LambdaResult lambdaSearch(const Eigen::VectorXd& float_amb, const Eigen::MatrixXd& Q, int m,
                          long max_nodes) {
  LambdaResult res;
  const auto n = float_amb.size();
  if (n == 0 || m < 1 || Q.rows() != n || Q.cols() != n || !float_amb.allFinite() ||
      !Q.allFinite()) {
    res.status = LambdaStatus::kBadInput;
    return res;
  }
  const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
  const Decorrelation dec = decorrelate(Qs);
  if (!dec.ok) {
    res.status = LambdaStatus::kNotPositiveDefinite;
    return res;
  }
  // Shift by an integer vector first: F(z) is invariant and the fractions keep full precision.
  const Eigen::VectorXd a0 = float_amb.array().round().matrix();
  const Eigen::VectorXd zhat = dec.Z.transpose() * (float_amb - a0);
  Eigen::MatrixXd zc;
  res.status = mlambdaSearch(zhat, dec.L, dec.D, m, max_nodes, zc, res.sq_norms);
  res.candidates = dec.Zinv.transpose() * zc;  // back to a-space: a = Z^-T z
  res.candidates.colwise() += a0;
  res.candidates = res.candidates.array().round().matrix();  // exact integers
  res.Z = dec.Z;
  res.D = dec.D;
  res.ok = res.status == LambdaStatus::kOk;
  return res;
}

}  // namespace canyon::gnss
