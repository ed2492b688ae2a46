#include "sim/city_model.h"

#include <algorithm>
#include <cmath>

namespace canyon::sim {
namespace {

// Box axes in the world frame (horizontal).
Eigen::Vector2d axisX(const CityBox& b) { return {std::cos(b.yaw), std::sin(b.yaw)}; }
Eigen::Vector2d axisY(const CityBox& b) { return {-std::sin(b.yaw), std::cos(b.yaw)}; }

}  // namespace

CityModel::CityModel(std::vector<CityBox> boxes, double cell_m) : boxes_(std::move(boxes)), cell_m_(cell_m) {
  if (boxes_.empty()) return;
  for (const CityBox& b : boxes_)
    for (int face = 0; face < 4; ++face) {
      const Eigen::Vector3d n = faceNormal(b, face);
      const Eigen::Vector2d n2 = n.head<2>();
      if (std::none_of(normals_.begin(), normals_.end(), [&](const Eigen::Vector2d& m) { return m.dot(n2) > 1.0 - 1e-12; }))
        normals_.push_back(n2);
    }
  double x1 = -kInf, y1 = -kInf;
  x0_ = kInf, y0_ = kInf;
  std::vector<Eigen::Vector4d> aabb;  // xmin, ymin, xmax, ymax
  for (const CityBox& b : boxes_) {
    const Eigen::Vector2d ex = axisX(b).cwiseAbs() * b.half_size.x() + axisY(b).cwiseAbs() * b.half_size.y();
    aabb.emplace_back(b.center_w.x() - ex.x(), b.center_w.y() - ex.y(), b.center_w.x() + ex.x(),
                      b.center_w.y() + ex.y());
    x0_ = std::min(x0_, aabb.back()[0]), y0_ = std::min(y0_, aabb.back()[1]);
    x1 = std::max(x1, aabb.back()[2]), y1 = std::max(y1, aabb.back()[3]);
    max_z_ = std::max(max_z_, b.z1);
  }
  nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0_) / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0_) / cell_m_)));
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  cell_top_.assign(cells_.size(), 0.0);
  auto clampCell = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    const int cx0 = clampCell((aabb[k][0] - x0_) / cell_m_, nx_), cx1 = clampCell((aabb[k][2] - x0_) / cell_m_, nx_);
    const int cy0 = clampCell((aabb[k][1] - y0_) / cell_m_, ny_), cy1 = clampCell((aabb[k][3] - y0_) / cell_m_, ny_);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        const auto c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx);
        cells_[c].push_back(static_cast<int>(k));
        cell_top_[c] = std::max(cell_top_[c], boxes_[k].z1);
      }
  }
}

Eigen::Vector3d CityModel::faceNormal(const CityBox& b, int face) {
  const Eigen::Vector2d ax = axisX(b), ay = axisY(b);
  switch (face) {
    case 0: return {ax.x(), ax.y(), 0.0};
    case 1: return {-ax.x(), -ax.y(), 0.0};
    case 2: return {ay.x(), ay.y(), 0.0};
    case 3: return {-ay.x(), -ay.y(), 0.0};
    case 4: return {0.0, 0.0, 1.0};
    default: return {0.0, 0.0, -1.0};
  }
}

bool CityModel::intersect(const CityBox& b, const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w,
                          double max_dist, double& t_hit, int& face) {
  // Slab test in the box frame (origin at the footprint centre, z up).
  const Eigen::Vector2d ax = axisX(b), ay = axisY(b);
  const Eigen::Vector2d dp = p_w.head<2>() - b.center_w;
  const double o[3] = {dp.dot(ax), dp.dot(ay), p_w.z() - 0.5 * (b.z0 + b.z1)};
  const double d[3] = {dir_w.head<2>().dot(ax), dir_w.head<2>().dot(ay), dir_w.z()};
  const double h[3] = {b.half_size.x(), b.half_size.y(), 0.5 * (b.z1 - b.z0)};
  double t0 = -kInf, t1 = kInf;
  int f0 = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (-h[k] - o[k]) * inv, tb = (h[k] - o[k]) * inv;
    // Entering through the -k face when the ray goes in +k, else through the +k face.
    int fa = 2 * k + 1;
    if (ta > tb) std::swap(ta, tb), fa = 2 * k;
    if (ta > t0) t0 = ta, f0 = fa;
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t1 < 0.0 || t0 > max_dist) return false;
  if (t0 < 0.0) {  // starts inside
    t_hit = 0.0;
    face = -1;
    return true;
  }
  t_hit = t0;
  face = f0;
  return true;
}

template <class Visit>
void CityModel::walk(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w, double max_dist, Visit&& visit) const {
  if (cells_.empty()) return;
  // Clip the horizontal ray to the grid rectangle.
  const double gx1 = x0_ + nx_ * cell_m_, gy1 = y0_ + ny_ * cell_m_;
  double t_in = 0.0, t_out = max_dist;
  const double o[2] = {p_w.x(), p_w.y()}, d[2] = {dir_w.x(), dir_w.y()};
  const double lo[2] = {x0_, y0_}, hi[2] = {gx1, gy1};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta), t_out = std::min(t_out, tb);
  }
  // A rising ray above the tallest box can hit nothing.
  if (dir_w.z() > 0.0) t_out = std::min(t_out, std::max(0.0, (max_z_ - p_w.z()) / dir_w.z()));
  if (t_in > t_out) return;
  const double sx = (o[0] + t_in * d[0] - x0_) / cell_m_, sy = (o[1] + t_in * d[1] - y0_) / cell_m_;
  int cx = std::clamp(static_cast<int>(std::floor(sx)), 0, nx_ - 1);
  int cy = std::clamp(static_cast<int>(std::floor(sy)), 0, ny_ - 1);
  const int step_x = d[0] > 0 ? 1 : -1, step_y = d[1] > 0 ? 1 : -1;
  const double inf = kInf;
  const double dtx = std::abs(d[0]) > 1e-15 ? cell_m_ / std::abs(d[0]) : inf;
  const double dty = std::abs(d[1]) > 1e-15 ? cell_m_ / std::abs(d[1]) : inf;
  double tx = std::abs(d[0]) > 1e-15 ? (x0_ + (cx + (step_x > 0 ? 1 : 0)) * cell_m_ - o[0]) / d[0] : inf;
  double ty = std::abs(d[1]) > 1e-15 ? (y0_ + (cy + (step_y > 0 ? 1 : 0)) * cell_m_ - o[1]) / d[1] : inf;
  double t_cell = t_in;
  while (true) {
    const double t_next = std::min({tx, ty, t_out});
    // Lowest height of the ray inside this cell.
    const double z_low = p_w.z() + std::min(t_cell * dir_w.z(), t_next * dir_w.z());
    const auto c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx);
    if (z_low <= cell_top_[c] && !cell(cx, cy).empty()) {
      if (visit(cell(cx, cy), t_next)) return;
    }
    if (t_next >= t_out) return;
    t_cell = t_next;
    if (tx < ty) {
      cx += step_x, tx += dtx;
      if (cx < 0 || cx >= nx_) return;
    } else {
      cy += step_y, ty += dty;
      if (cy < 0 || cy >= ny_) return;
    }
  }
}

bool CityModel::blocked(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w, double max_dist) const {
  bool hit = false;
  walk(p_w, dir_w, max_dist, [&](const std::vector<int>& ids, double) {
    for (int id : ids) {
      double t;
      int f;
      if (intersect(boxes_[static_cast<std::size_t>(id)], p_w, dir_w, max_dist, t, f)) return hit = true;
    }
    return false;
  });
  return hit;
}

std::optional<RayHit> CityModel::firstHit(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w,
                                          double max_dist) const {
  RayHit best;
  best.distance = kInf;
  walk(p_w, dir_w, max_dist, [&](const std::vector<int>& ids, double t_cell_end) {
    for (int id : ids) {
      double t;
      int f;
      if (intersect(boxes_[static_cast<std::size_t>(id)], p_w, dir_w, std::min(max_dist, best.distance), t, f) &&
          t < best.distance) {
        best.distance = t, best.box_id = id, best.face = f;
      }
    }
    // A hit inside this cell cannot be beaten by a later cell.
    return best.distance <= t_cell_end;
  });
  if (best.box_id < 0) return std::nullopt;
  best.point_w = p_w + best.distance * dir_w;
  best.normal_w = best.face >= 0 ? faceNormal(boxes_[static_cast<std::size_t>(best.box_id)], best.face)
                                 : Eigen::Vector3d(-dir_w);
  return best;
}

std::vector<Reflection> CityModel::reflections(const Eigen::Vector3d& p_rx, const Eigen::Vector3d& u,
                                               double max_excess_m) const {
  std::vector<Reflection> out;
  for (const Eigen::Vector2d& n2 : normals_) {
    const Eigen::Vector3d n(n2.x(), n2.y(), 0.0);
    const double nu = n.dot(u);
    if (nu <= 1e-9) continue;  // the satellite is behind facades of this orientation
    const Eigen::Vector3d mirrored = u - 2.0 * nu * n;
    // Q is at most max_excess / (2 n.u) from the facade plane, i.e. that far / (n.u) along the ray.
    const auto hit = firstHit(p_rx, mirrored, max_excess_m / (2.0 * nu * nu));
    if (!hit || hit->face < 0 || hit->face > 3 || hit->normal_w.dot(n) < 1.0 - 1e-9) continue;
    const double h = n.dot(p_rx - hit->point_w);
    const double excess = 2.0 * h * nu;
    if (h <= 0.0 || excess > max_excess_m) continue;
    if (blocked(hit->point_w + 1e-6 * n, u)) continue;
    out.push_back({hit->box_id, hit->face, hit->point_w, n, excess});
  }
  std::sort(out.begin(), out.end(), [](const Reflection& a, const Reflection& b) {
    return a.excess_m != b.excess_m ? a.excess_m < b.excess_m : a.box_id < b.box_id;
  });
  return out;
}

}  // namespace canyon::sim
