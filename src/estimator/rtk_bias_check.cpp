// The window's place against its code (RtkEstimator::checkBias, translateWindow): every epoch's
// code at the solved antenna goes to the bias monitor (bias_monitor.h); when the consensus of the
// last seconds calls the window off by delta, the whole window is moved by delta. A pull toward
// the consensus (a position factor with its covariance) was tried first and moved the window by
// centimetres: the marginalization prior and the held fixes hold its place to centimetres, right
// or wrong (docs/rtk_ins.md, "Session 13").
#include <cstdio>
#include <map>

#include "estimator/ambiguity_hold.h"
#include "estimator/marginalization.h"
#include "estimator/rtk_estimator.h"

namespace canyon::estimator {

using gnss::SatId;
using gnss::SignalSd;

void RtkEstimator::checkBias(const gnss::SdEpoch& sd, EpochState& s, const std::set<SatId>& reflections,
                             RtkEpochResult& out) {
  std::vector<double> sigma(sd.signals.size(), gnss::kNaN);
  for (std::size_t i = 0; i < sd.signals.size(); ++i) {
    const SignalSd& x = sd.signals[i];
    const auto it = screen_.find(x.sat);
    const double f = it == screen_.end() ? 1.0 : std::max(1.0, it->second);
    if (!reflections.count(x.sat) && std::isfinite(f))
      sigma[i] = std::sqrt(2.0 * f * cmp_.codeVariance(x.sat, x.band, x.el, x.cn0_dbhz));
    last_los_[{x.sat, x.band}] = {x.sat_pos_rover, x.wavelength_m};
  }
  bias_monitor_.addEpoch(sd, antenna(s), sigma);
  const auto v = bias_monitor_.check();
  if (!v || !v->off) return;
  translateWindow(v->offset);
  solve(10);
  bias_monitor_.clear();
  const Eigen::Vector3d enu = R_enu_ecef_ * v->offset;
  char buf[160];
  std::snprintf(buf, sizeof buf, "window %.1f m off the code of the last seconds: moved by E %.1f N %.1f U %.1f m",
                v->offset.norm(), enu.x(), enu.y(), enu.z());
  out.note = buf;
}

// The window's shape is kept and its place moved by delta (ECEF, m): every position block, the
// SD ambiguities by the range change they absorb (SD phase = rho_r - rho_b + lambda N, and
// rho_r(p + delta) = rho_r(p) - u^T delta, so N += u^T delta / lambda), and with them the
// linearization points of the marginalization prior and the integers of the hold constraints,
// so that every factor but the code (and anything else absolute) has the residual it had.
void RtkEstimator::translateWindow(const Eigen::Vector3d& delta) {
  const Eigen::Vector3d p = antenna(*window_.latest());
  std::map<const double*, Eigen::VectorXd> shift;
  for (auto& e : window_.epochs()) {
    Eigen::Map<Eigen::Vector3d>(e->p) += delta;
    shift[e->p] = delta;
  }
  for (auto& [key, a] : window_.ambiguities()) {
    const auto it = last_los_.find({key.sat, key.band});
    if (it == last_los_.end()) continue;
    const double dn = (it->second.first - p).normalized().dot(delta) / it->second.second;
    a->value[0] += dn;
    shift[a->value] = Eigen::VectorXd::Constant(1, dn);
  }
  std::vector<ceres::ResidualBlockId> ids;
  window_.problem().GetResidualBlocks(&ids);
  for (ceres::ResidualBlockId id : ids) {
    const ceres::CostFunction* f = window_.problem().GetCostFunctionForResidualBlock(id);
    if (auto* prior = dynamic_cast<MarginalizationPrior*>(const_cast<ceres::CostFunction*>(f))) {
      for (const auto& b : prior->blocks())
        if (const auto it = shift.find(b.address); it != shift.end()) prior->shiftBlock(b.address, it->second);
    } else if (auto* hold = dynamic_cast<AmbiguityHold*>(const_cast<ceres::CostFunction*>(f))) {
      std::vector<double*> blocks;
      window_.problem().GetParameterBlocksForResidualBlock(id, &blocks);
      const auto i = shift.find(blocks[0]), ref = shift.find(blocks[1]);
      hold->shift((i != shift.end() ? i->second(0) : 0.0) - (ref != shift.end() ? ref->second(0) : 0.0));
    }
  }
  information_fresh_ = false;
}

}  // namespace canyon::estimator
