#include "sim/city_builder.h"

#include <algorithm>
#include <cmath>

#include "sim/random.h"

namespace canyon::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Cuts a span into pieces of roughly [lo, hi] m.
std::vector<double> cut(double span, double lo, double hi, Rng& rng) {
  const int n_min = std::max(1, static_cast<int>(std::ceil(span / hi)));
  const int n_max = std::max(n_min, static_cast<int>(std::floor(span / lo)));
  const int n = rng.uniformInt(n_min, n_max);
  std::vector<double> w(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (double& x : w) sum += (x = rng.uniform(1.0, 2.0));
  for (double& x : w) x *= span / sum;
  return w;
}

CityBox decorate(CityBox b, Rng& rng) {
  b.texture = rng.uniformInt(0, kFacadeVariants - 1);
  b.shade = rng.uniform(0.7, 1.15);
  b.texture_offset_m = {rng.uniform(0.0, 64.0), rng.uniform(0.0, 64.0)};
  return b;
}

// The street of city.streets that a lot [x0, x1] x [y0, y1] fronts (its facade lies within the
// setback of the street's facade line), or null.
const StreetSpec* frontedStreet(const CitySpec& city, const StreetGrid& grid, double x0, double y0, double x1,
                                double y1) {
  const double tol = city.setback_m + 1e-6;
  for (const StreetSpec& t : city.streets) {
    const bool ew = t.axis == "ew";
    const int n = ew ? grid.countEw() : grid.countNs();
    const int i = n / 2 + t.offset;
    if (i < 0 || i >= n) continue;
    const double c = ew ? grid.ewY(i) : grid.nsX(i), half = 0.5 * (ew ? grid.ewWidth(i) : grid.nsWidth(i));
    const double lo = ew ? y0 : x0, hi = ew ? y1 : x1;
    if (std::abs(hi - (c - half)) <= tol || std::abs(lo - (c + half)) <= tol) return &t;
  }
  return nullptr;
}

}  // namespace

std::vector<CityBox> buildBuildings(const CitySpec& city, const StreetGrid& grid) {
  std::vector<CityBox> out;
  Rng rng(deriveSeed(city.seed, "buildings"));
  if (city.procedural) {
    for (const Rect& block : grid.blocks()) {
      const Rect r{block.x0 + city.setback_m, block.y0 + city.setback_m, block.x1 - city.setback_m,
                   block.y1 - city.setback_m};
      if (r.width() < 2.0 || r.height() < 2.0) continue;
      const std::vector<double> wx = cut(r.width(), city.lot_min_m, city.lot_max_m, rng);
      const std::vector<double> wy = cut(r.height(), city.lot_min_m, city.lot_max_m, rng);
      double y = r.y0;
      for (double dy : wy) {
        double x = r.x0;
        for (double dx : wx) {
          const bool gap = rng.bernoulli(city.gap_probability);
          // One draw per lot whichever range applies, so the other lots keep their heights.
          const StreetSpec* street = frontedStreet(city, grid, x, y, x + dx, y + dy);
          const double h = street ? rng.uniform(street->height_min_m, street->height_max_m)
                                  : rng.uniform(city.height_min_m, city.height_max_m);
          if (!gap) {
            CityBox b;
            b.center_w = {x + dx / 2, y + dy / 2};
            b.half_size = {dx / 2, dy / 2};
            b.z1 = h;
            out.push_back(decorate(b, rng));
          }
          x += dx;
        }
        y += dy;
      }
    }
  }
  for (const BuildingSpec& s : city.buildings) {
    CityBox b;
    b.center_w = {s.e_m, s.n_m};
    b.half_size = {s.size_e_m / 2, s.size_n_m / 2};
    b.yaw = s.yaw_deg * kDegToRad;
    b.z1 = s.height_m;
    out.push_back(decorate(b, rng));
  }
  return out;
}

std::vector<CityBox> buildTunnel(const TunnelSpec& tunnel, const VehicleTrajectory& traj, double lane_offset_m) {
  std::vector<CityBox> out;
  if (!tunnel.enabled) return out;
  const double s0 = traj.at(tunnel.start_s).s, s1 = traj.at(tunnel.start_s + tunnel.duration_s).s;
  if (s1 - s0 < 1.0) return out;
  // Chunks of at most 8 m; consecutive chunks on a straight merge into one box.
  const int n = static_cast<int>(std::ceil((s1 - s0) / 8.0));
  const double step = (s1 - s0) / n;
  std::vector<std::pair<double, double>> spans;
  for (int k = 0; k < n; ++k) {
    const double sa = s0 + k * step, sb = sa + step;
    const bool straight = traj.path().at(sa).kappa == 0.0 && traj.path().at(sb).kappa == 0.0 &&
                          traj.path().at(sa).heading == traj.path().at(sb).heading;
    if (straight && !spans.empty() && spans.back().second == sa &&
        traj.path().at(spans.back().first).heading == traj.path().at(sa).heading &&
        traj.path().at(spans.back().first).kappa == 0.0)
      spans.back().second = sb;
    else
      spans.emplace_back(sa, sb);
  }
  constexpr double kWall = 0.5, kRoof = 1.0;
  for (const auto& [sa, sb] : spans) {
    const PathPoint p = traj.path().at(0.5 * (sa + sb));
    const Eigen::Vector2d fwd(std::cos(p.heading), std::sin(p.heading)), left(-fwd.y(), fwd.x());
    // The path runs lane_offset_m right of the street centre line; chunks overlap a little so
    // that the roof has no cracks on curves.
    const Eigen::Vector2d centre = p.p + lane_offset_m * left;
    CityBox b;
    b.yaw = p.heading;
    b.shade = 0.8;
    b.half_size = {0.5 * (sb - sa) + 0.3, kTunnelHalfWidth_m + kWall};
    b.center_w = centre;
    b.kind = BoxKind::TunnelRoof;
    b.z0 = tunnel.ceiling_m, b.z1 = tunnel.ceiling_m + kRoof;
    out.push_back(b);
    for (double side : {1.0, -1.0}) {
      CityBox w = b;
      w.kind = BoxKind::TunnelWall;
      w.half_size = {0.5 * (sb - sa) + 0.3, 0.5 * kWall};
      w.center_w = centre + side * (kTunnelHalfWidth_m + 0.5 * kWall) * left;
      w.z0 = 0.0, w.z1 = tunnel.ceiling_m;
      out.push_back(w);
    }
  }
  return out;
}

}  // namespace canyon::sim
