#include "gnss/stochastic_model.h"

#include <algorithm>
#include <cmath>

#include "common/diagnostics.h"
#include "common/geodesy.h"

namespace canyon::gnss {

double elevationVariance(double sigma0, double el) {
  const double s2 = sigma0 * sigma0;
  if (el >= 30.0 * kDeg) return s2;
  const double s = std::sin(std::max(el, 1.0 * kDeg));
  return s2 / (s * s);
}

void CmpTracker::update(SatId sat, char band, GpsTime t, double code_m, double phase_m, bool slip, double d_iono_m) {
  Arc& a = arcs_[{sat, band}];
  if (!std::isfinite(code_m) || !std::isfinite(phase_m)) {
    a = Arc{};
    return;
  }
  const double cmp = code_m - phase_m;
  const bool restart = slip || !std::isfinite(a.last_cmp) || (t - a.last_t) > opt_.cmp_max_gap_s || (t - a.last_t) <= 0.0;
  if (restart) {
    a = Arc{};
  } else {
    double d = cmp - a.last_cmp;
    // Code delay and phase advance: the ionosphere enters CMP twice.
    if (std::isfinite(d_iono_m)) d -= 2.0 * d_iono_m;
    a.window.push_back(d);
    while (static_cast<int>(a.window.size()) > opt_.cmp_window) a.window.pop_front();
    double trend = 0.0;
    if (!std::isfinite(d_iono_m) && a.window.size() >= 3) {
      for (double v : a.window) trend += v;
      trend /= static_cast<double>(a.window.size());
    }
    a.indicator = d - trend;
  }
  a.last_cmp = cmp;
  a.last_phase = phase_m;
  a.last_t = t;
}

double CmpTracker::indicator(SatId sat, char band) const {
  auto it = arcs_.find({sat, band});
  return it == arcs_.end() ? kNaN : it->second.indicator;
}

double CmpTracker::meanSquare(SatId sat, char band) const {
  auto it = arcs_.find({sat, band});
  if (it == arcs_.end() || it->second.window.size() < 2) return kNaN;
  const auto& w = it->second.window;
  double mean = 0.0;
  for (double v : w) mean += v;
  mean /= static_cast<double>(w.size());
  double ms = 0.0;
  for (double v : w) ms += (v - mean) * (v - mean);
  return ms / static_cast<double>(w.size() - 1);
}

double CmpTracker::cn0Factor(SatId sat, char band, double el, double cn0, double tolerance_db,
                             double slope_db) const {
  if (!opt_.cn0_weighting) return 1.0;
  const double d = cn0_.deficit(sat.sys, band, el, cn0);
  if (!std::isfinite(d) || d <= tolerance_db) return 1.0;
  return std::pow(10.0, (d - tolerance_db) / slope_db);
}

double CmpTracker::cmpExtraVariance(const Arc& a) const {
  if (a.window.size() < 2) return 0.0;
  double mean = 0.0, ms = 0.0;
  for (double v : a.window) mean += v;
  mean /= static_cast<double>(a.window.size());
  for (double v : a.window) ms += (v - mean) * (v - mean);
  ms /= static_cast<double>(a.window.size() - 1);
  const double noise = 2.0 * opt_.sigma0_code_m * opt_.sigma0_code_m;
  return std::max(0.0, ms - noise) / 2.0;
}

double CmpTracker::codeVariance(SatId sat, char band, double el, double cn0) const {
  const double k_cn0 = cn0Factor(sat, band, el, cn0, opt_.cn0_tolerance_db, opt_.cn0_slope_db);
  const double base = elevationVariance(opt_.sigma0_code_m, el) * k_cn0;
  if (opt_.model == StochasticModel::Elevation) return base;
  auto it = arcs_.find({sat, band});
  if (it == arcs_.end() || !std::isfinite(it->second.indicator)) return base;  // no CMP yet: elevation model
  if (opt_.cmp_formula == CmpFormula::Paper) {
    // sigma^2(dCMP) = sigma0^2 / sin^2(dCMP), as printed; floored so that dCMP = 0 stays finite.
    const double s = std::sin(it->second.indicator);
    return opt_.sigma0_code_m * opt_.sigma0_code_m / std::max(s * s, 1e-4);
  }
  return base + cmpExtraVariance(it->second);
}

double CmpTracker::phaseVariance(SatId sat, char band, double el, double cn0) const {
  const double k_cn0 =
      opt_.cn0_weights_phase ? cn0Factor(sat, band, el, cn0, opt_.cn0_phase_tolerance_db, opt_.cn0_phase_slope_db) : 1.0;
  const double base = elevationVariance(opt_.sigma0_phase_m, el) * k_cn0;
  if (opt_.model == StochasticModel::Elevation || !opt_.cmp_weights_phase) return base;
  auto it = arcs_.find({sat, band});
  if (it == arcs_.end() || !std::isfinite(it->second.indicator)) return base;
  const double ratio = opt_.sigma0_phase_m / opt_.sigma0_code_m;
  return base + ratio * ratio * cmpExtraVariance(it->second);
}

StochasticModel parseStochasticModel(const std::string& s) {
  if (s == "elevation") return StochasticModel::Elevation;
  if (s == "cmp") return StochasticModel::Cmp;
  throw UsageError("unknown stochastic model '" + s + "' (elevation, cmp)");
}

}  // namespace canyon::gnss
