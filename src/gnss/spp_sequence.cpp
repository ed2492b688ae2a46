// SppSequence: epoch-to-epoch position prior and inter-system clock offset tracking.
#include <algorithm>

#include "gnss/spp.h"

namespace canyon::gnss {
namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

ClockPrior SppSequence::clockPrior() const {
  ClockPrior p;
  p.sigma_m = opt_.isb_sigma_m;
  if (!opt_.track_isb || ref_ < 0) return p;
  const auto min_n = static_cast<size_t>(std::max(opt_.isb_min_samples, 1));
  for (size_t s = 0; s < static_cast<size_t>(kNumSystems); ++s) {
    if (static_cast<int>(s) == ref_) {
      p.valid[s] = true;  // offset 0 by definition
    } else if (isb_[s].size() >= min_n) {
      p.valid[s] = true;
      p.offset_m[s] = median(isb_[s]);
    }
  }
  if (!p.any()) p.valid.fill(false);
  return p;
}

SppSolution SppSequence::solve(const ObsEpoch& epoch, const NavData& nav) {
  SppPrior prior;
  prior.pos = last_pos_;
  prior.clocks = clockPrior();
  SppSolution sol = solveSpp(epoch, nav, opt_, prior);
  if (!sol.valid) return sol;
  last_pos_ = sol.pos;
  if (!opt_.track_isb) return sol;
  std::array<int, kNumSystems> used{};
  for (const auto& s : sol.sats)
    if (s.used) ++used[static_cast<size_t>(systemIndex(s.sat.sys))];
  if (ref_ < 0) {
    for (int s = 0; s < kNumSystems && ref_ < 0; ++s)
      if (sol.clock_valid[s] && used[static_cast<size_t>(s)] >= 3) ref_ = s;
    if (ref_ < 0) return sol;
  }
  const auto r = static_cast<size_t>(ref_);
  if (!sol.clock_valid[r] || used[r] < 3) return sol;
  const auto window = static_cast<size_t>(std::max(opt_.isb_window, 1));
  // GLONASS is left free: its FDMA signals carry an inter-frequency bias per channel, so its
  // "system offset" is not one constant and a median constraint would bias the solution (on
  // the Septentrio static set it adds 0.1 m of 3D error).
  const auto glo = static_cast<size_t>(systemIndex(System::GLO));
  for (size_t s = 0; s < static_cast<size_t>(kNumSystems); ++s) {
    if (s == r || s == glo || !sol.clock_valid[s] || used[s] < 3) continue;
    auto& h = isb_[s];
    h.push_back(sol.clock_m[s] - sol.clock_m[r]);
    if (h.size() > window) h.erase(h.begin());
  }
  return sol;
}

void SppSequence::reset() {
  last_pos_.reset();
  ref_ = -1;
  for (auto& h : isb_) h.clear();
}

}  // namespace canyon::gnss
