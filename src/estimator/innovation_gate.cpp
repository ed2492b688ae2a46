#include "estimator/innovation_gate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "estimator/dd_factors.h"

namespace canyon::estimator {

std::set<gnss::SatId> codeInnovationOutliers(const gnss::SdEpoch& sd, const Eigen::Vector3d& p_pred,
                                             const std::function<double(const gnss::SignalSd&)>& sigma_sd_m,
                                             double sigma_pred_m, double gate_sigma) {
  std::map<std::pair<int, char>, std::vector<const gnss::SignalSd*>> groups;
  for (const gnss::SignalSd& x : sd.signals)
    if (std::isfinite(x.code_m)) groups[{gnss::systemIndex(x.sat.sys), x.band}].push_back(&x);
  std::set<gnss::SatId> out;
  for (const auto& [key, sigs] : groups) {
    if (sigs.size() < 3) continue;  // no median worth the name
    std::vector<double> e;
    for (const gnss::SignalSd* x : sigs) e.push_back(x->code_m - (sagnacRange(x->sat_pos_rover, p_pred) - x->base_range_m));
    std::vector<double> sorted = e;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double c = sorted[sorted.size() / 2];
    std::vector<gnss::SatId> bad;
    for (std::size_t i = 0; i < sigs.size(); ++i) {
      const double s = std::hypot(sigma_sd_m(*sigs[i]), sigma_pred_m);
      if (std::abs(e[i] - c) > gate_sigma * s) bad.push_back(sigs[i]->sat);
    }
    if (2 * bad.size() > sigs.size()) continue;
    out.insert(bad.begin(), bad.end());
  }
  return out;
}

std::set<gnss::SatId> dopplerInnovationOutliers(const gnss::SdEpoch& sd, const Eigen::Vector3d& p_pred,
                                                const Eigen::Vector3d& v_pred,
                                                const std::function<double(const gnss::SignalSd&)>& sigma_mps,
                                                double sigma_pred_mps, double gate_sigma) {
  std::vector<const gnss::SignalSd*> sigs;  // one signal per satellite
  std::set<gnss::SatId> seen;
  for (const gnss::SignalSd& x : sd.signals)
    if (std::isfinite(x.rover_doppler_hz) && x.rover_doppler_hz != 0.0 && seen.insert(x.sat).second) sigs.push_back(&x);
  std::set<gnss::SatId> out;
  if (sigs.size() < 4) return out;
  std::vector<double> e;
  for (const gnss::SignalSd* x : sigs) {
    const Eigen::Vector3d u = (x->sat_pos_rover - p_pred).normalized();
    e.push_back(-x->rover_doppler_hz * x->wavelength_m - u.dot(x->sat_vel - v_pred) + x->sat_clock_drift_mps);
  }
  std::vector<double> sorted = e;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double c = sorted[sorted.size() / 2];
  std::vector<gnss::SatId> bad;
  for (std::size_t i = 0; i < sigs.size(); ++i)
    if (std::abs(e[i] - c) > gate_sigma * std::hypot(sigma_mps(*sigs[i]), sigma_pred_mps)) bad.push_back(sigs[i]->sat);
  if (2 * bad.size() > sigs.size()) return out;
  out.insert(bad.begin(), bad.end());
  return out;
}

}  // namespace canyon::estimator
