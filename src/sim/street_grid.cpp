#include "sim/street_grid.h"

#include <cmath>

#include "sim/random.h"

namespace canyon::sim {
namespace {

// Centre lines of n streets with the middle one at 0, `block` apart between facades.
void layout(int n, double block, const std::vector<double>& w, std::vector<double>& c) {
  c.assign(static_cast<std::size_t>(n), 0.0);
  const int mid = n / 2;
  for (int i = mid + 1; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    c[k] = c[k - 1] + w[k - 1] / 2 + block + w[k] / 2;
  }
  for (int i = mid - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    c[k] = c[k + 1] - w[k + 1] / 2 - block - w[k] / 2;
  }
}

}  // namespace

StreetGrid::StreetGrid(const CitySpec& city) : sidewalk_(city.sidewalk_m) {
  Rng rng(deriveSeed(city.seed, "street-widths"));
  for (int i = 0; i < city.streets_ns; ++i)
    ns_w_.push_back(rng.uniform(city.street_width_min_m, city.street_width_max_m));
  for (int j = 0; j < city.streets_ew; ++j)
    ew_w_.push_back(rng.uniform(city.street_width_min_m, city.street_width_max_m));
  // Streets with their own width (the draws above stay, so the other widths do not change).
  for (const StreetSpec& t : city.streets) {
    std::vector<double>& w = t.axis == "ew" ? ew_w_ : ns_w_;
    const int i = static_cast<int>(w.size()) / 2 + t.offset;
    if (i >= 0 && i < static_cast<int>(w.size())) w[static_cast<std::size_t>(i)] = t.width_m;
  }
  layout(city.streets_ns, city.block_m, ns_w_, ns_x_);
  layout(city.streets_ew, city.block_m, ew_w_, ew_y_);

  // Facade lines bounding the blocks, including the outer ring.
  std::vector<double> xe, ye;  // pairs (start, end) of block spans
  auto spans = [&](const std::vector<double>& c, const std::vector<double>& w, std::vector<double>& out) {
    out.push_back(c.front() - w.front() / 2 - city.block_m);
    for (std::size_t k = 0; k < c.size(); ++k) {
      out.push_back(c[k] - w[k] / 2);
      out.push_back(c[k] + w[k] / 2);
    }
    out.push_back(c.back() + w.back() / 2 + city.block_m);
  };
  spans(ns_x_, ns_w_, xe);
  spans(ew_y_, ew_w_, ye);
  for (std::size_t a = 0; a + 1 < ye.size(); a += 2)
    for (std::size_t b = 0; b + 1 < xe.size(); b += 2) blocks_.push_back({xe[b], ye[a], xe[b + 1], ye[a + 1]});
  extent_ = {xe.front(), ye.front(), xe.back(), ye.back()};
}

int StreetGrid::nearestNs(double x) const {
  int best = 0;
  for (int i = 1; i < countNs(); ++i)
    if (std::abs(nsX(i) - x) < std::abs(nsX(best) - x)) best = i;
  return best;
}

int StreetGrid::nearestEw(double y) const {
  int best = 0;
  for (int j = 1; j < countEw(); ++j)
    if (std::abs(ewY(j) - y) < std::abs(ewY(best) - y)) best = j;
  return best;
}

}  // namespace canyon::sim
