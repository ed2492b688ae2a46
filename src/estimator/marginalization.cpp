#include "estimator/marginalization.h"

#include <algorithm>
#include <map>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "estimator/linearization.h"
#include "imu/so3.h"

namespace canyon::estimator {
namespace {

// S = diag(1 / sqrt(A_ii)) (1 where A_ii is not positive), so that S A S has a unit diagonal.
// The truncation of unobservable directions is relative to the largest eigenvalue or pivot; on A
// itself that mixes units: an attitude held by the IMU to microradians (information 1e12) would
// make every position direction known to worse than 6 cm (information under 250) "unobservable"
// and drop it from the prior, so the window forgot where it was in exactly its weak directions.
Eigen::VectorXd jacobiScale(const Eigen::MatrixXd& A) {
  return A.diagonal().unaryExpr([](double a) { return a > 0.0 ? 1.0 / std::sqrt(a) : 1.0; });
}

}  // namespace

MarginalizationPrior::MarginalizationPrior(std::vector<Block> blocks, Eigen::MatrixXd J0, Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), J0_(std::move(J0)), r0_(std::move(r0)) {
  for (const auto& b : blocks_) mutable_parameter_block_sizes()->push_back(b.ambient_size);
  set_num_residuals(static_cast<int>(r0_.size()));
}

std::vector<double*> MarginalizationPrior::parameterBlocks() const {
  std::vector<double*> p;
  for (const auto& b : blocks_) p.push_back(b.address);
  return p;
}

bool MarginalizationPrior::shiftBlock(const double* address, const Eigen::VectorXd& d) {
  for (Block& b : blocks_)
    if (b.address == address && !b.manifold && b.x0.size() == d.size()) {
      b.x0 += d;
      return true;
    }
  return false;
}

bool MarginalizationPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int total_tangent = static_cast<int>(J0_.cols());
  Eigen::VectorXd dx(total_tangent);
  int off = 0;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    if (b.manifold) {
      if (!b.manifold->Minus(parameters[i], b.x0.data(), dx.data() + off)) return false;
    } else {
      dx.segment(off, b.tangent_size) = Eigen::Map<const Eigen::VectorXd>(parameters[i], b.ambient_size) - b.x0;
    }
    off += b.tangent_size;
  }
  Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
  r = r0_ + J0_ * dx;
  if (!jacobians) return true;
  off = 0;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    if (jacobians[i]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[i], num_residuals(),
                                                                                         b.ambient_size);
      if (b.manifold) {
        // d(Minus(x, x0))/dx in ambient coordinates: the tangent derivative T = dMinus(x [+] e, x0)/de
        // times MinusJacobian(x) (the pseudo-inverse of PlusJacobian). T = I to first order; for
        // the quaternion manifold it is exact: Minus(x, x0) = phi / 2 with phi = Log(R_x R_x0^T) and
        // x [+] e turning R_x into Exp(2 e) R_x, so T = Jl^-1(phi) = Jr^-1(-phi).
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> mj(b.tangent_size, b.ambient_size);
        if (!b.manifold->MinusJacobian(parameters[i], mj.data())) return false;
        if (dynamic_cast<const ceres::EigenQuaternionManifold*>(b.manifold)) {
          const Eigen::Vector3d phi = 2.0 * dx.segment<3>(off);
          J = J0_.middleCols(off, 3) * imu::rightJacobianInvSO3(-phi) * mj;
        } else {
          J = J0_.middleCols(off, b.tangent_size) * mj;
        }
      } else {
        J = J0_.middleCols(off, b.tangent_size);
      }
    }
    off += b.tangent_size;
  }
  return true;
}

const MarginalizationPrior* marginalize(ceres::Problem& problem, const std::vector<double*>& drop, double eps) {
  const std::set<double*> drop_set(drop.begin(), drop.end());
  const std::vector<ceres::ResidualBlockId> residuals = residualBlocksTouching(problem, drop);
  // Kept blocks: variable blocks connected to the dropped ones, in a stable order.
  std::vector<double*> keep;
  for (auto rid : residuals) {
    std::vector<double*> ps;
    problem.GetParameterBlocksForResidualBlock(rid, &ps);
    for (double* p : ps)
      if (!drop_set.count(p) && !problem.IsParameterBlockConstant(p) &&
          std::find(keep.begin(), keep.end(), p) == keep.end())
        keep.push_back(p);
  }
  BlockLayout layout;
  for (double* p : drop)
    if (!problem.IsParameterBlockConstant(p)) layout.add(problem, p);
  const int m = layout.tangentSize();
  for (double* p : keep) layout.add(problem, p);
  const int n = layout.tangentSize();
  const int k = n - m;

  const MarginalizationPrior* prior = nullptr;
  if (k > 0 && !residuals.empty()) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    accumulate(problem, residuals, layout, H, g);
    Eigen::MatrixXd Hs = H.bottomRightCorner(k, k);
    Eigen::VectorXd gs = g.tail(k);
    if (m > 0) {
      // Pseudo-inverse of H_mm through the eigen-decomposition of its Jacobi-scaled form:
      // unobservable directions of the dropped blocks carry no information and must not inflate
      // the prior.
      const Eigen::VectorXd sm = jacobiScale(H.topLeftCorner(m, m));
      const Eigen::MatrixXd Hmm = sm.asDiagonal() * H.topLeftCorner(m, m) * sm.asDiagonal();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Hmm + Hmm.transpose()));
      const double tol = eps * std::max(1.0, es.eigenvalues().cwiseAbs().maxCoeff());
      Eigen::VectorXd inv = es.eigenvalues().unaryExpr([tol](double l) { return l > tol ? 1.0 / l : 0.0; });
      const Eigen::MatrixXd Hmm_inv =
          sm.asDiagonal() * (es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose()) * sm.asDiagonal();
      const Eigen::MatrixXd Hkm = H.bottomLeftCorner(k, m);
      Hs -= Hkm * Hmm_inv * Hkm.transpose();
      gs -= Hkm * Hmm_inv * g.head(m);
    }
    // Square root of H* from the pivoted LDLT of its Jacobi-scaled form A = S H* S (an order of
    // magnitude cheaper than the eigendecomposition for the hundred-odd ambiguities of a window):
    //     A = P^T L D L^T P,   J0 = D^(1/2) L^T P S^-1,   r0 = D^(-1/2) L^-1 P S g*,
    // so J0^T J0 = H*, J0^T r0 = g*. Pivots at or below tol (relative to the largest) are
    // unobservable directions: zero rows.
    const Eigen::VectorXd sk = jacobiScale(Hs);
    const Eigen::MatrixXd A = sk.asDiagonal() * Hs * sk.asDiagonal();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (A + A.transpose()));
    const Eigen::VectorXd d = ldlt.vectorD();
    const double tol = eps * std::max(1.0, d.cwiseAbs().maxCoeff());
    Eigen::VectorXd s(k), s_inv(k);
    for (int i = 0; i < k; ++i) {
      s(i) = d(i) > tol ? std::sqrt(d(i)) : 0.0;
      s_inv(i) = d(i) > tol ? 1.0 / std::sqrt(d(i)) : 0.0;
    }
    const Eigen::MatrixXd PtL = ldlt.transpositionsP().transpose() * Eigen::MatrixXd(ldlt.matrixL());
    const Eigen::MatrixXd J0 = s.asDiagonal() * PtL.transpose() * sk.cwiseInverse().asDiagonal();
    const Eigen::VectorXd r0 = s_inv.asDiagonal() * ldlt.matrixL().solve(ldlt.transpositionsP() * sk.cwiseProduct(gs));
    std::vector<MarginalizationPrior::Block> blocks;
    for (double* p : keep) {
      const BlockLayout::Block& b = *layout.find(p);
      blocks.push_back({p, b.ambient, b.tangent, b.manifold, Eigen::Map<const Eigen::VectorXd>(p, b.ambient)});
    }
    auto* cost = new MarginalizationPrior(std::move(blocks), J0, r0);
    problem.AddResidualBlock(cost, nullptr, cost->parameterBlocks());
    prior = cost;
  }
  for (auto rid : residuals) problem.RemoveResidualBlock(rid);
  for (double* p : drop) problem.RemoveParameterBlock(p);
  return prior;
}

Eigen::MatrixXd informationMatrix(ceres::Problem& problem, const std::vector<double*>& blocks) {
  BlockLayout layout;
  for (double* p : blocks) layout.add(problem, p);
  const int n = layout.tangentSize();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  accumulate(problem, residualBlocksTouching(problem, blocks), layout, H, g);
  return H;
}

}  // namespace canyon::estimator
