#include "sim/scene.h"

#include <algorithm>
#include <cmath>

#include "sim/texture_paint.h"

namespace canyon::sim {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ(), kDown = -Eigen::Vector3d::UnitZ();
const Eigen::Vector3d kEast = Eigen::Vector3d::UnitX(), kNorth = Eigen::Vector3d::UnitY();

// The viewer's right when looking at a face with outward normal n (horizontal).
Eigen::Vector3d rightOf(const Eigen::Vector3d& n) { return {-n.y(), n.x(), 0.0}; }

Eigen::Vector3d v3(const Eigen::Vector2d& p, double z) { return {p.x(), p.y(), z}; }

// Row offset that puts the bottom of a wrapping texture of `period` texels on the ground.
double groundAligned(double height_m, double texels_per_m, double period) {
  return period - std::fmod(height_m * texels_per_m, period);
}

}  // namespace

Scene::Scene(const World& world, const TextureBank& textures) : world_(world), tex_(textures) {
  // Sun from the south-east, 50 deg up: facades differ in brightness by orientation.
  const double az = 135.0 * kDeg, el = 50.0 * kDeg;
  sun_w_ = {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
  for (const CityBox& b : world.city.boxes()) addBox(b);
  addGround();
}

double Scene::light(const Eigen::Vector3d& n) const { return 0.55 + 0.45 * std::max(0.0, n.dot(sun_w_)); }

void Scene::add(const Eigen::Vector3d& o, const Eigen::Vector3d& eu, double lu, const Eigen::Vector3d& ev, double lv,
                const Eigen::Vector3d& n, const Texture& tex, double s0, double t0, double su, double sv, double gain) {
  SceneQuad q;
  q.o = o, q.eu = eu, q.ev = ev, q.n = n, q.lu = lu, q.lv = lv, q.tex = &tex;
  q.s0 = s0, q.t0 = t0, q.su = su, q.sv = sv;
  const auto g = static_cast<float>(gain * light(n));
  q.gain = {g, g, g};
  static_.push_back(q);
}

void Scene::addBox(const CityBox& b) {
  const bool tunnel = b.kind != BoxKind::Building;
  for (int face = 0; face < 4; ++face) {
    const Eigen::Vector3d n = CityModel::faceNormal(b, face);
    const double h_n = face < 2 ? b.half_size.x() : b.half_size.y(), h_t = face < 2 ? b.half_size.y() : b.half_size.x();
    const Eigen::Vector3d u = rightOf(n);
    const Eigen::Vector3d c = v3(b.center_w, 0.0) + h_n * n;
    const Eigen::Vector3d o = c - h_t * u + b.z1 * kUp;
    const double lv = b.z1 - b.z0;
    if (tunnel) {
      const Texture& t = tex_.tunnelWall();
      add(o, u, 2 * h_t, kDown, lv, n, t, 0.0, groundAligned(b.z1, kTunnelTexelsPerM, t.height()), kTunnelTexelsPerM,
          kTunnelTexelsPerM, b.shade);
    } else {
      const Texture& t = tex_.facade(b.texture);
      add(o, u, 2 * h_t, kDown, lv, n, t, b.texture_offset_m.x() * kFacadeTexelsPerM,
          groundAligned(b.z1, kFacadeTexelsPerM, t.height()), kFacadeTexelsPerM, kFacadeTexelsPerM, b.shade);
    }
  }
  const Eigen::Vector3d ax = CityModel::faceNormal(b, 0), ay = CityModel::faceNormal(b, 2);
  const Eigen::Vector3d c = v3(b.center_w, 0.0);
  add(c - b.half_size.x() * ax + b.half_size.y() * ay + b.z1 * kUp, ax, 2 * b.half_size.x(), -ay, 2 * b.half_size.y(),
      kUp, tex_.roof(), 0.0, 0.0, kRoofTexelsPerM, kRoofTexelsPerM, b.shade);
  if (b.kind == BoxKind::TunnelRoof)  // the ceiling, seen from below
    add(c - b.half_size.x() * ax - b.half_size.y() * ay + b.z0 * kUp, ax, 2 * b.half_size.x(), ay, 2 * b.half_size.y(),
        kDown, tex_.tunnelRoof(), 0.0, 0.0, kTunnelTexelsPerM, kTunnelTexelsPerM, 1.6);
}

void Scene::addGround() {
  const StreetGrid& g = world_.grid;
  const Rect& e = g.extent();
  // Terrain beyond the city, 5 cm below the streets so it never fights with them.
  constexpr double kMargin = 2000.0;
  add({e.x0 - kMargin, e.y1 + kMargin, -0.05}, kEast, e.width() + 2 * kMargin, -kNorth, e.height() + 2 * kMargin, kUp,
      tex_.terrain(), 0.0, 0.0, kTerrainTexelsPerM, kTerrainTexelsPerM, 1.0);
  for (const Rect& r : g.blocks())
    add({r.x0, r.y1, 0.0}, kEast, r.width(), -kNorth, r.height(), kUp, tex_.plaza(), 0.0, 0.0, kPlazaTexelsPerM,
        kPlazaTexelsPerM, 1.0);
  const double sw = g.sidewalk();
  const double sw_tpm = tex_.sidewalk().height() / std::max(sw, 0.1);
  // North-south streets: road between crossing squares, sidewalks along the same spans.
  for (int i = 0; i < g.countNs(); ++i) {
    const double x = g.nsX(i), rh = g.nsRoadHalf(i);
    std::vector<double> cuts = {e.y0};
    for (int j = 0; j < g.countEw(); ++j) cuts.push_back(g.ewY(j) - g.ewRoadHalf(j)), cuts.push_back(g.ewY(j) + g.ewRoadHalf(j));
    cuts.push_back(e.y1);
    const Texture& road = tex_.road(true, i);
    for (std::size_t k = 0; k + 1 < cuts.size(); k += 2) {
      const double ya = cuts[k], yb = cuts[k + 1];
      add({x - rh, ya, 0.0}, kNorth, yb - ya, kEast, 2 * rh, kUp, road, (ya - e.y0) * kRoadTexelsPerM, 0.0,
          kRoadTexelsPerM, road.height() / (2 * rh), 1.0);
      if (sw > 0.0) {
        add({x + rh, ya, 0.0}, kNorth, yb - ya, kEast, sw, kUp, tex_.sidewalk(), (ya - e.y0) * kSidewalkTexelsPerM, 0.0,
            kSidewalkTexelsPerM, sw_tpm, 1.0);
        add({x - rh, yb, 0.0}, -kNorth, yb - ya, -kEast, sw, kUp, tex_.sidewalk(), (e.y1 - yb) * kSidewalkTexelsPerM, 0.0,
            kSidewalkTexelsPerM, sw_tpm, 1.0);
      }
    }
  }
  // East-west streets: road between crossing squares, sidewalks between facade lines.
  for (int j = 0; j < g.countEw(); ++j) {
    const double y = g.ewY(j), rh = g.ewRoadHalf(j);
    std::vector<double> road_cuts = {e.x0}, walk_cuts = {e.x0};
    for (int i = 0; i < g.countNs(); ++i) {
      road_cuts.push_back(g.nsX(i) - g.nsRoadHalf(i)), road_cuts.push_back(g.nsX(i) + g.nsRoadHalf(i));
      walk_cuts.push_back(g.nsX(i) - g.nsWidth(i) / 2), walk_cuts.push_back(g.nsX(i) + g.nsWidth(i) / 2);
    }
    road_cuts.push_back(e.x1), walk_cuts.push_back(e.x1);
    const Texture& road = tex_.road(false, j);
    for (std::size_t k = 0; k + 1 < road_cuts.size(); k += 2) {
      const double xa = road_cuts[k], xb = road_cuts[k + 1];
      add({xa, y + rh, 0.0}, kEast, xb - xa, -kNorth, 2 * rh, kUp, road, (xa - e.x0) * kRoadTexelsPerM, 0.0,
          kRoadTexelsPerM, road.height() / (2 * rh), 1.0);
    }
    if (sw > 0.0)
      for (std::size_t k = 0; k + 1 < walk_cuts.size(); k += 2) {
        const double xa = walk_cuts[k], xb = walk_cuts[k + 1];
        add({xb, y + rh, 0.0}, -kEast, xb - xa, kNorth, sw, kUp, tex_.sidewalk(), (e.x1 - xb) * kSidewalkTexelsPerM,
            0.0, kSidewalkTexelsPerM, sw_tpm, 1.0);
        add({xa, y - rh, 0.0}, kEast, xb - xa, -kNorth, sw, kUp, tex_.sidewalk(), (xa - e.x0) * kSidewalkTexelsPerM,
            0.0, kSidewalkTexelsPerM, sw_tpm, 1.0);
      }
  }
  // Crossing squares (zebras at their edges).
  for (int j = 0; j < g.countEw(); ++j)
    for (int i = 0; i < g.countNs(); ++i) {
      const double hx = g.nsRoadHalf(i), hy = g.ewRoadHalf(j);
      const Texture& t = tex_.crossing(i, j);
      add({g.nsX(i) - hx, g.ewY(j) + hy, 0.0}, kEast, 2 * hx, -kNorth, 2 * hy, kUp, t, 0.0, 0.0, t.width() / (2 * hx),
          t.height() / (2 * hy), 1.0);
    }
}

void Scene::objectQuads(double t, const Eigen::Vector3d& p_w, double range_m, std::vector<SceneQuad>& out) const {
  const bool color = tex_.color();
  for (const TrafficObject& o : world_.traffic.objects()) {
    const ObjectPose pose = o.at(t);
    const double L = o.size.x(), W = o.size.y(), H = o.size.z();
    if ((pose.center_w - p_w.head<2>()).norm() > range_m + L) continue;
    const Eigen::Vector3d fx(std::cos(pose.yaw), std::sin(pose.yaw), 0.0), fy(-fx.y(), fx.x(), 0.0);
    const Eigen::Vector3d c = v3(pose.center_w, 0.0);
    const ObjectTextures tx = tex_.object(o.cls, o.variant);
    auto face = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& eu, double lu, const Eigen::Vector3d& ev,
                    double lv, const Eigen::Vector3d& n, const Texture* tex) {
      SceneQuad q;
      q.o = origin, q.eu = eu, q.ev = ev, q.n = n, q.lu = lu, q.lv = lv, q.tex = tex;
      q.su = tex->width() / lu, q.sv = tex->height() / lv;
      const double g = o.shade * light(n);
      for (int k = 0; k < 3; ++k) q.gain[static_cast<std::size_t>(k)] = static_cast<float>(color ? g * o.tint[k] : g);
      q.label = o.id;
      out.push_back(q);
    };
    const Eigen::Vector3d top = H * kUp;
    face(c + 0.5 * L * fx - 0.5 * W * fy + top, fy, W, kDown, H, fx, tx.front);
    face(c - 0.5 * L * fx + 0.5 * W * fy + top, -fy, W, kDown, H, -fx, tx.back);
    face(c + 0.5 * W * fy + 0.5 * L * fx + top, -fx, L, kDown, H, fy, tx.side_left);
    face(c - 0.5 * W * fy - 0.5 * L * fx + top, fx, L, kDown, H, -fy, tx.side_right);
    face(c + 0.5 * L * fx + 0.5 * W * fy + top, -fx, L, -fy, W, kUp, tx.top);
  }
}

}  // namespace canyon::sim
