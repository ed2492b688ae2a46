#include "sim/speed_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon::sim {

double SpeedProfile::transitionTime(double v0, double v1) const {
  if (v0 == v1) return 0.0;
  return std::max(1.875 * std::abs(v1 - v0) / accel_, kMinTransition_s);
}

double SpeedProfile::reach(double v0, double d) const {
  // transitionDistance(v0, v) grows with v: bisection.
  double lo = 0.0, hi = v0 + std::sqrt(2.0 * accel_ * d) + 1.0;
  if (transitionDistance(v0, hi) <= d) return hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (transitionDistance(v0, mid) <= d ? lo : hi) = mid;
  }
  return lo;
}

void SpeedProfile::addConst(double v, double dur) {
  if (dur <= 0.0) return;
  pieces_.push_back({t_, dur, s_, v, 0.0});
  t_ += dur;
  s_ += v * dur;
}

void SpeedProfile::addTransition(double v0, double v1) {
  const double dur = transitionTime(v0, v1);
  if (dur <= 0.0) return;
  pieces_.push_back({t_, dur, s_, v0, v1 - v0});
  t_ += dur;
  s_ += 0.5 * (v0 + v1) * dur;
}

SpeedProfile::SpeedProfile(std::vector<SpeedZone> zones, double length, double cruise, double max_accel)
    : accel_(max_accel) {
  // Zones bracketed by the start (standing) and the end of the path.
  if (zones.empty() || zones.front().s0 > 0.0 || zones.front().v > 0.0) zones.insert(zones.begin(), {0.0, 0.0, 0.0, 0.0});
  zones.push_back({length, length, 0.0, std::numeric_limits<double>::infinity()});
  for (auto& z : zones) z.v = std::min(z.v, cruise);
  const std::size_t n = zones.size();
  std::vector<double> gap(n, 0.0);  // free distance after zone k
  for (std::size_t k = 0; k + 1 < n; ++k) {
    gap[k] = zones[k + 1].s0 - zones[k].s1;
    if (gap[k] < -1e-9) throw std::invalid_argument("trajectory: speed zones overlap");
    gap[k] = std::max(0.0, gap[k]);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) zones[k + 1].v = std::min(zones[k + 1].v, reach(zones[k].v, gap[k]));
  for (std::size_t k = n - 1; k > 0; --k) zones[k - 1].v = std::min(zones[k - 1].v, reach(zones[k].v, gap[k - 1]));
  for (const auto& z : zones)
    if (z.s1 > z.s0 && z.v < 0.3)
      throw std::invalid_argument("trajectory: a turn at s = " + std::to_string(z.s0) +
                                  " m cannot be reached at speed; move stops or turns apart");

  for (std::size_t k = 0; k < n; ++k) {
    const SpeedZone& z = zones[k];
    if (z.s1 > z.s0) addConst(z.v, (z.s1 - z.s0) / z.v);
    if (k + 1 == n) break;
    if (z.v == 0.0) addConst(0.0, z.dwell_s);
    // Peak speed of the gap: the largest vp <= cruise whose up and down transitions fit.
    const double va = z.v, vb = zones[k + 1].v, len = gap[k];
    double lo = std::max(va, vb), hi = std::max(lo, cruise);
    auto need = [&](double vp) { return transitionDistance(va, vp) + transitionDistance(vp, vb); };
    if (need(hi) > len) {
      for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        (need(mid) <= len ? lo : hi) = mid;
      }
      hi = lo;
    }
    const double vp = hi;
    if (len <= 1e-12) continue;
    addTransition(va, vp);
    const double cruise_len = len - need(vp);
    if (vp > 0.0) addConst(vp, std::max(0.0, cruise_len) / vp);
    addTransition(vp, vb);
    // Snap to the zone start so that rounding does not accumulate over many zones.
    s_ = zones[k + 1].s0;
  }
  arrival_s_ = t_;
}

AlongTrack SpeedProfile::at(double t) const {
  AlongTrack out;
  if (pieces_.empty()) return out;
  if (t >= t_) {  // at the end of the path, standing
    out.s = s_;
    return out;
  }
  t = std::max(t, 0.0);
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double v, const Piece& p) { return v < p.t0; });
  const Piece& p = *(it == pieces_.begin() ? it : it - 1);
  const double tau = t - p.t0;
  if (p.dv == 0.0) {
    out.s = p.s0 + p.v0 * tau;
    out.v = p.v0;
    return out;
  }
  const double T = p.dur, x = tau / T;
  const double x2 = x * x, x3 = x2 * x;
  out.s = p.s0 + p.v0 * tau + p.dv * T * (2.5 * x3 * x - 3.0 * x3 * x2 + x3 * x3);
  out.v = p.v0 + p.dv * (10 * x3 - 15 * x3 * x + 6 * x3 * x2);
  out.a = p.dv / T * (30 * x2 - 60 * x3 + 30 * x3 * x);
  out.j = p.dv / (T * T) * (60 * x - 180 * x2 + 120 * x3);
  return out;
}

}  // namespace canyon::sim
