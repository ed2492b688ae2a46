#include "estimator/gnss_window.h"

#include <algorithm>

#include "estimator/marginalization.h"

namespace canyon::estimator {
namespace {

// r = (x - x0) / sigma on one scalar block: the weak initial prior of a new ambiguity, which also
// removes the common-offset rank deficiency of single-difference ambiguities under double differences.
class ScalarPrior : public ceres::SizedCostFunction<1, 1> {
 public:
  ScalarPrior(double x0, double sigma) : x0_(x0), w_(1.0 / sigma) {}
  bool Evaluate(double const* const* x, double* r, double** j) const override {
    r[0] = w_ * (x[0][0] - x0_);
    if (j && j[0]) j[0][0] = w_;
    return true;
  }

 private:
  double x0_, w_;
};

std::unique_ptr<ceres::Problem> makeProblem() {
  ceres::Problem::Options o;
  o.enable_fast_removal = true;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return std::make_unique<ceres::Problem>(o);
}

}  // namespace

GnssWindow::GnssWindow(int max_epochs) : max_epochs_(std::max(2, max_epochs)), problem_(makeProblem()) {}

GnssWindow::~GnssWindow() = default;

EpochState& GnssWindow::addEpoch(GpsTime t, bool inertial) {
  auto s = std::make_unique<EpochState>();
  s->time = t;
  s->inertial = inertial;
  problem_->AddParameterBlock(s->p, 3);
  problem_->AddParameterBlock(s->v, 3);
  problem_->AddParameterBlock(s->d, 1);
  if (inertial) {
    problem_->AddParameterBlock(s->q, 4, &quat_);
    problem_->AddParameterBlock(s->b, 6);
  }
  epochs_.push_back(std::move(s));
  return *epochs_.back();
}

Ambiguity& GnssWindow::ambiguity(const AmbiguityKey& k, double init, double prior_sigma_cyc, bool* created) {
  auto it = ambs_.find(k);
  if (created) *created = it == ambs_.end();
  if (it != ambs_.end()) return *it->second;
  auto a = std::make_unique<Ambiguity>();
  a->value[0] = init;
  problem_->AddParameterBlock(a->value, 1);
  problem_->AddResidualBlock(new ScalarPrior(init, prior_sigma_cyc), nullptr, a->value);
  return *(ambs_[k] = std::move(a));
}

Ambiguity* GnssWindow::findAmbiguity(const AmbiguityKey& k) {
  auto it = ambs_.find(k);
  return it == ambs_.end() ? nullptr : it->second.get();
}

void GnssWindow::marginalizeOld() {
  while (static_cast<int>(epochs_.size()) > max_epochs_) {
    EpochState& old = *epochs_.front();
    std::vector<double*> drop{old.p, old.v, old.d};
    if (old.inertial) {
      drop.push_back(old.q);
      drop.push_back(old.b);
    }
    // Ambiguities last used at or before the oldest epoch leave with it.
    std::vector<AmbiguityKey> gone;
    for (auto& [k, a] : ambs_)
      if (a->last_used <= old.time) {
        drop.push_back(a->value);
        gone.push_back(k);
      }
    marginalize(*problem_, drop);
    for (const auto& k : gone) ambs_.erase(k);
    epochs_.pop_front();
  }
}

void GnssWindow::reset() {
  problem_ = makeProblem();
  epochs_.clear();
  ambs_.clear();
}

std::vector<std::vector<double*>> GnssWindow::variableGroups() const {
  std::vector<std::vector<double*>> groups;
  for (const auto& e : epochs_) {
    groups.push_back({e->p, e->v, e->d});
    if (e->inertial) groups.back().insert(groups.back().end(), {e->q, e->b});
  }
  groups.emplace_back();
  for (const auto& [k, a] : ambs_) groups.back().push_back(a->value);
  return groups;
}

std::vector<double*> GnssWindow::variableBlocks() const {
  std::vector<double*> b;
  for (const auto& g : variableGroups()) b.insert(b.end(), g.begin(), g.end());
  return b;
}

}  // namespace canyon::estimator
