#pragma once
// Integer least squares for GNSS ambiguities: LAMBDA decorrelation and MLAMBDA search.
//
// Problem: given the float ambiguities a (n) with covariance Q (n x n, symmetric positive
// definite), find the m integer vectors z with the smallest squared norms
//     F(z) = (z - a)^T Q^-1 (z - a).
//
// 1. LTDL factorisation (Teunissen 1995, "The least-squares ambiguity decorrelation adjustment",
//    J Geodesy 70:65-82; de Jonge & Tiberius 1996, LGR-12): Q = L^T D L, L unit lower
//    triangular, D diagonal. Row k of L and D[k] are peeled off from the last row upwards:
//        D[k] = Q[k,k],  L[k,0..k] = Q[k,0..k] / D[k],  Q[0..k-1,0..k-1] -= D[k] l_k l_k^T.
//    D[k] is the variance of a_k conditioned on a_{k+1..n-1}.
// 2. Decorrelation (Z-transform): z = Z^T a, Q_z = Z^T Q Z = (L Z)^T D (L Z), where Z is a
//    product of
//      - integer Gauss transformations Z_ij = I - mu e_i e_j^T (i > j, mu = round(L[i,j])):
//        column j of L minus mu times column i, so that |L[i,j]| <= 1/2;
//      - permutations of k and k+1 when D[k] + L[k+1,k]^2 D[k+1] < D[k+1]; with
//        del = D[k] + L[k+1,k]^2 D[k+1], eta = D[k]/del, lam = D[k+1] L[k+1,k]/del:
//          D'[k] = eta D[k+1], D'[k+1] = del, L'[k+1,k] = lam,
//          L'[k..k+1, 0..k-1] = [[-L[k+1,k], 1], [eta, lam]] L[k..k+1, 0..k-1],
//          columns k and k+1 of L below row k+1 swapped.
//    The order of the steps follows the MLAMBDA reduction (Chang, Yang & Zhou 2005, "MLAMBDA:
//    a modified LAMBDA method for integer least-squares estimation", J Geodesy 79:552-565,
//    Alg. 3.2 with lazy transformations and symmetric pivoting: after a permutation at k the
//    sweep moves back to k+1 instead of restarting). Z is unimodular (integer, |det Z| = 1), so
//    integers map one-to-one to integers: a = Z^-T z.
// 3. Search (MLAMBDA, Chang et al. 2005, Alg. 4.2): depth-first enumeration from level n-1 to
//    0 of the conditional estimates
//        zbar_k = zhat_k + sum_{j>k} L[j,k] (z_j - zbar_j),
//        F(z) = sum_k (z_k - zbar_k)^2 / D[k],
//    visiting integers in Schnorr-Euchner zig-zag order around zbar_k, with the ellipsoid
//    shrunk to the m-th best norm found so far once m candidates are held.
//
// Bad input (sizes, non-finite values, Q not positive definite) gives ok = false, never an
// abort. The search is bounded by a node count; hitting it gives status kSearchLimit.
#include <Eigen/Core>

namespace canyon::gnss {

enum class LambdaStatus {
  kOk,
  kBadInput,           ///< empty, mismatched sizes, non-finite values or m < 1
  kNotPositiveDefinite,
  kSearchLimit,        ///< the node budget ran out before the search closed (results partial)
};
const char* toString(LambdaStatus s);

/// Q = L^T D L with L unit lower triangular. Returns false (L, D unspecified) unless every
/// conditional variance D[k] is positive, finite and above rel_tol * max diag(Q).
bool ltdl(const Eigen::MatrixXd& Q, Eigen::MatrixXd& L, Eigen::VectorXd& D, double rel_tol = 1e-12);

/// Result of the Z-transform: Q_z = Z^T Q Z = L^T diag(D) L.
struct Decorrelation {
  Eigen::MatrixXd Z;     ///< n x n unimodular, z = Z^T a
  Eigen::MatrixXd Zinv;  ///< Z^-1, also integer (a = Zinv^T z)
  Eigen::MatrixXd L;     ///< unit lower triangular factor of Q_z
  Eigen::VectorXd D;     ///< conditional variances of Q_z (search order n-1 .. 0)
  int permutations = 0;
  bool ok = false;
};
/// LAMBDA/MLAMBDA reduction of Q. max_steps caps the number of permutations (a capped result is
/// still a valid, less decorrelated, unimodular transform).
Decorrelation decorrelate(const Eigen::MatrixXd& Q, int max_steps = 100000);

/// The m best integer vectors of the ILS problem in the transformed space, given zhat = Z^T a
/// and Q_z = L^T D L. candidates: n x m, sq_norms ascending. Returns kSearchLimit if max_nodes
/// nodes were visited; fewer than m candidates exist only then.
LambdaStatus mlambdaSearch(const Eigen::VectorXd& zhat, const Eigen::MatrixXd& L,
                           const Eigen::VectorXd& D, int m, long max_nodes,
                           Eigen::MatrixXd& candidates, Eigen::VectorXd& sq_norms);

struct LambdaResult {
  Eigen::MatrixXd candidates;  ///< n x m integer ambiguity vectors in the original space, best first
  Eigen::VectorXd sq_norms;    ///< m squared norms (z - a)^T Q^-1 (z - a), ascending
  Eigen::MatrixXd Z;           ///< the decorrelating transform, z = Z^T a
  Eigen::VectorXd D;           ///< conditional variances of the decorrelated Q_z (for success rates)
  LambdaStatus status = LambdaStatus::kBadInput;
  bool ok = false;
};

/// LAMBDA: decorrelation then MLAMBDA search for the m best integer vectors (m >= 1; m = 2 gives
/// what the ratio test needs). The float vector is first shifted by round(a) so that large
/// ambiguities (1e8 cycles) lose no precision. Q is symmetrised as (Q + Q^T)/2.
LambdaResult lambdaSearch(const Eigen::VectorXd& float_amb, const Eigen::MatrixXd& Q, int m = 2,
                          long max_nodes = 2'000'000);

}  // namespace canyon::gnss
