#include "estimator/linearization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace canyon::estimator {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMap = Eigen::Map<RowMajor>;

// The robust weight rho'(s) of a residual with squared norm s, and the cost term rho(s).
double robust(const ceres::LossFunction* loss, double s, double* weight) {
  if (!loss) {
    *weight = 1.0;
    return s;
  }
  double rho[3];
  loss->Evaluate(s, rho);
  *weight = std::max(rho[1], 0.0);
  return rho[0];
}

}  // namespace

int BlockLayout::add(const ceres::Problem& problem, double* block) {
  if (const Block* b = find(block)) return b->offset;
  Block b;
  b.offset = size_;
  b.ambient = problem.ParameterBlockSize(block);
  b.tangent = problem.ParameterBlockTangentSize(block);
  b.manifold = problem.GetManifold(block);
  map_.emplace(block, b);
  order_.push_back(block);
  size_ += b.tangent;
  return b.offset;
}

const BlockLayout::Block* BlockLayout::find(const double* block) const {
  const auto it = map_.find(block);
  return it == map_.end() ? nullptr : &it->second;
}

std::vector<ceres::ResidualBlockId> residualBlocksTouching(const ceres::Problem& problem,
                                                           const std::vector<double*>& blocks) {
  std::unordered_set<ceres::ResidualBlockId> touching;
  std::vector<ceres::ResidualBlockId> rs;
  for (double* p : blocks) {
    problem.GetResidualBlocksForParameterBlock(p, &rs);
    touching.insert(rs.begin(), rs.end());
  }
  std::vector<ceres::ResidualBlockId> all, out;
  problem.GetResidualBlocks(&all);
  for (auto id : all)
    if (touching.count(id)) out.push_back(id);
  return out;
}

std::vector<ResidualTerm> residualTerms(const ceres::Problem& problem,
                                        const std::vector<ceres::ResidualBlockId>& residual_blocks) {
  std::vector<ResidualTerm> terms(residual_blocks.size());
  for (std::size_t k = 0; k < residual_blocks.size(); ++k) {
    const ceres::ResidualBlockId rid = residual_blocks[k];
    terms[k].cost = problem.GetCostFunctionForResidualBlock(rid);
    terms[k].loss = problem.GetLossFunctionForResidualBlock(rid);
    problem.GetParameterBlocksForResidualBlock(rid, &terms[k].params);
  }
  return terms;
}

double accumulate(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& residual_blocks,
                  const BlockLayout& layout, Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  return accumulate(residualTerms(problem, residual_blocks), layout, H, g);
}

double evaluateCost(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& residual_blocks) {
  return evaluateCost(residualTerms(problem, residual_blocks));
}

namespace {

// sign * J^T J into H's lower triangle (and, with mirror, each touched block's transpose into the
// upper one) and sign * J^T r into g; returns the terms' cost.
double addTerms(const std::vector<ResidualTerm>& terms, const BlockLayout& layout, double sign, bool mirror,
                Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  // Scratch reused across residual blocks: no allocation once it has grown to the largest block.
  std::vector<double> r, ambient, tangent, plus, gram;
  std::vector<double*> jac_ptrs;
  struct Column {   // a parameter block of the residual that is in the layout
    std::size_t i;  // its index among the residual's parameter blocks
    const BlockLayout::Block* b;
  };
  std::vector<Column> cols;
  struct Run {
    int offset;  // in the layout
    int col;     // in the residual's tangent Jacobian
    int size;
  };
  std::vector<Run> runs;
  Eigen::VectorXd gt;
  double cost = 0.0;
  for (const ResidualTerm& term : terms) {
    const std::vector<double*>& params = term.params;
    const ceres::CostFunction* f = term.cost;
    const int nr = f->num_residuals();
    const std::size_t np = params.size();
    const std::vector<int32_t>& sizes = f->parameter_block_sizes();
    std::size_t total = 0;
    for (std::size_t i = 0; i < np; ++i) total += static_cast<std::size_t>(nr * sizes[i]);
    r.resize(static_cast<std::size_t>(nr));
    ambient.resize(total);
    jac_ptrs.resize(np);
    for (std::size_t i = 0, at = 0; i < np; at += static_cast<std::size_t>(nr * sizes[i]), ++i)
      jac_ptrs[i] = ambient.data() + at;
    if (!f->Evaluate(params.data(), r.data(), jac_ptrs.data())) continue;  // skip a failed linearization
    Eigen::Map<Eigen::VectorXd> res(r.data(), nr);
    double w = 1.0;
    cost += 0.5 * robust(term.loss, res.squaredNorm(), &w);
    const double sw = std::sqrt(w);

    // The tangent-space Jacobian of the blocks in the layout, scaled by sqrt(w), as one dense
    // nr x T matrix whose columns are in layout order. Blocks that are neighbours in the layout
    // (p, v, d, q, b of one state) then form one run, so that the products below go to H in a few
    // large pieces rather than many 3 x 3 ones.
    cols.clear();
    for (std::size_t i = 0; i < np; ++i)
      if (const BlockLayout::Block* b = layout.find(params[i])) cols.push_back({i, b});
    if (cols.empty()) continue;
    std::sort(cols.begin(), cols.end(), [](const Column& a, const Column& c) { return a.b->offset < c.b->offset; });
    runs.clear();
    int T = 0;
    for (const Column& c : cols) {
      if (!runs.empty() && runs.back().offset + runs.back().size == c.b->offset)
        runs.back().size += c.b->tangent;
      else
        runs.push_back({c.b->offset, T, c.b->tangent});
      T += c.b->tangent;
    }
    tangent.resize(static_cast<std::size_t>(nr * T));
    RowMap Jt(tangent.data(), nr, T);
    int col = 0;
    for (const Column& c : cols) {
      const BlockLayout::Block* b = c.b;
      RowMap Ja(jac_ptrs[c.i], nr, b->ambient);
      if (b->manifold) {
        plus.resize(static_cast<std::size_t>(b->ambient * b->tangent));
        b->manifold->PlusJacobian(params[c.i], plus.data());
        Jt.middleCols(col, b->tangent).noalias() = sw * (Ja * RowMap(plus.data(), b->ambient, b->tangent));
      } else {
        Jt.middleCols(col, b->tangent) = sw * Ja;
      }
      col += b->tangent;
    }
    gram.resize(static_cast<std::size_t>(T * T));
    Eigen::Map<Eigen::MatrixXd> G(gram.data(), T, T);
    // A residual of a few rows (a Doppler, a random walk) is an outer product: no GEMM packing.
    if (nr <= 4)
      G.noalias() = Jt.transpose().lazyProduct(Jt);
    else
      G.noalias() = Jt.transpose() * Jt;
    gt.noalias() = sw * (Jt.transpose() * res);
    // Lower triangle only (runs are in layout order); accumulate() copies it to the upper one
    // once at the end, updateLinearization() (mirror) block by block.
    for (std::size_t a = 0; a < runs.size(); ++a) {
      const Run& ra = runs[a];
      if (sign > 0.0)
        g.segment(ra.offset, ra.size) += gt.segment(ra.col, ra.size);
      else
        g.segment(ra.offset, ra.size) -= gt.segment(ra.col, ra.size);
      for (std::size_t c = 0; c <= a; ++c) {
        const Run& rc = runs[c];
        auto Hac = H.block(ra.offset, rc.offset, ra.size, rc.size);
        const auto Gac = G.block(ra.col, rc.col, ra.size, rc.size);
        if (!mirror) {
          Hac += Gac;
        } else if (c < a) {
          if (sign > 0.0) Hac += Gac; else Hac -= Gac;
          H.block(rc.offset, ra.offset, rc.size, ra.size) = Hac.transpose();
        } else {  // a diagonal block: its lower triangle, then mirrored
          if (sign > 0.0) Hac.triangularView<Eigen::Lower>() += Gac; else Hac.triangularView<Eigen::Lower>() -= Gac;
          Hac.triangularView<Eigen::StrictlyUpper>() = Hac.transpose();
        }
      }
    }
  }
  return cost;
}

}  // namespace

double accumulate(const std::vector<ResidualTerm>& terms, const BlockLayout& layout, Eigen::MatrixXd& H,
                  Eigen::VectorXd& g) {
  const double cost = addTerms(terms, layout, 1.0, false, H, g);
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  return cost;
}

double updateLinearization(const std::vector<ResidualTerm>& terms, const BlockLayout& layout, double sign,
                           Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  return addTerms(terms, layout, sign, true, H, g);
}

double evaluateCost(const std::vector<ResidualTerm>& terms) {
  std::vector<double> r;
  double cost = 0.0;
  for (const ResidualTerm& term : terms) {
    const int nr = term.cost->num_residuals();
    r.resize(static_cast<std::size_t>(nr));
    if (!term.cost->Evaluate(term.params.data(), r.data(), nullptr)) return std::numeric_limits<double>::infinity();
    double w = 1.0;
    cost += 0.5 * robust(term.loss, Eigen::Map<Eigen::VectorXd>(r.data(), nr).squaredNorm(), &w);
  }
  return cost;
}

}  // namespace canyon::estimator
