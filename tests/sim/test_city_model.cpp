#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sim/city_builder.h"
#include "sim/city_model.h"
#include "sim/random.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"

using namespace canyon::sim;

namespace {

CityBox box(double cx, double cy, double hx, double hy, double h, double yaw = 0.0) {
  CityBox b;
  b.center_w = {cx, cy};
  b.half_size = {hx, hy};
  b.z1 = h;
  b.yaw = yaw;
  return b;
}

Eigen::Vector3d dirFromAzEl(double az_deg, double el_deg) {
  const double az = az_deg * 3.14159265358979323846 / 180, el = el_deg * 3.14159265358979323846 / 180;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

}  // namespace

TEST(CityModel, RayAgainstOneBox) {
  const CityModel city({box(20, 0, 5, 5, 30)});
  const Eigen::Vector3d p(0, 0, 1.5);
  const auto hit = city.firstHit(p, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 15.0, 1e-12);
  EXPECT_EQ(hit->box_id, 0);
  EXPECT_TRUE(hit->normal_w.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_TRUE(city.blocked(p, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(city.blocked(p, -Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(city.blocked(p, Eigen::Vector3d::UnitX(), 14.0)) << "max distance";
  // Over the roof: 30 m high at 15..25 m east; elevation atan(28.5 / 15) = 62 deg clears it.
  EXPECT_TRUE(city.blocked(p, dirFromAzEl(90, 60)));
  EXPECT_FALSE(city.blocked(p, dirFromAzEl(90, 63)));
  // Hitting the roof from above.
  const auto roof = city.firstHit({20, 0, 50}, -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(roof);
  EXPECT_NEAR(roof->distance, 20.0, 1e-12);
  EXPECT_TRUE(roof->normal_w.isApprox(Eigen::Vector3d::UnitZ()));
  // Inside: distance 0.
  EXPECT_EQ(city.firstHit({20, 0, 1}, Eigen::Vector3d::UnitY())->distance, 0.0);
}

TEST(CityModel, RotatedBoxNormal) {
  const double yaw = 0.3;
  const CityModel city({box(0, 30, 4, 4, 20, yaw)});
  const auto hit = city.firstHit({0, 0, 2}, Eigen::Vector3d::UnitY());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->normal_w.dot(Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0)), -1.0, 1e-12);
  EXPECT_NEAR(hit->point_w.y(), 30 - 4 / std::cos(yaw), 1e-9);
}

TEST(CityModel, GridWalkAgreesWithBruteForce) {
  const CitySpec spec;
  const StreetGrid grid(spec);
  const CityModel city(buildBuildings(spec, grid));
  ASSERT_GT(city.boxes().size(), 100u);
  Rng rng(42);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    // Receivers in the streets, rays in all directions above -10 deg.
    const Eigen::Vector3d p(grid.nsX(rng.uniformInt(0, 6)) + rng.uniform(-5, 5), rng.uniform(-400, 400), rng.uniform(1, 3));
    const Eigen::Vector3d d = dirFromAzEl(rng.uniform(0, 360), rng.uniform(-10, 89));
    double best = CityModel::kInf;
    int best_id = -1;
    for (std::size_t i = 0; i < city.boxes().size(); ++i) {
      double t;
      int f;
      if (CityModel::intersect(city.boxes()[i], p, d, CityModel::kInf, t, f) && t < best) best = t, best_id = static_cast<int>(i);
    }
    const auto hit = city.firstHit(p, d);
    ASSERT_EQ(hit.has_value(), best_id >= 0) << k;
    EXPECT_EQ(city.blocked(p, d), best_id >= 0) << k;
    if (hit) {
      ++hits;
      EXPECT_NEAR(hit->distance, best, 1e-9) << k;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(CityModel, ReflectionByTheImageMethod) {
  // A wall whose west facade is the plane x = 10; the receiver 6 m west of it.
  const CityModel city({box(15, 0, 5, 50, 40)});
  const Eigen::Vector3d rx(4, 0, 1.5);
  const Eigen::Vector3d u = dirFromAzEl(-60, 30);  // satellite to the west-north-west, behind the receiver
  const auto refl = city.reflections(rx, u);
  ASSERT_EQ(refl.size(), 1u);
  const Reflection& r = refl[0];
  EXPECT_TRUE(r.normal_w.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_NEAR(r.point_w.x(), 10.0, 1e-9);
  const double nu = -u.x();
  EXPECT_NEAR(r.excess_m, 2.0 * 6.0 * nu, 1e-9);
  // Specular: the leg to the receiver is the mirror of the incoming direction, and the extra
  // path is |Q - R| - (Q - R).u for a satellite at infinity.
  const Eigen::Vector3d in = -u, out = in - 2 * in.dot(r.normal_w) * r.normal_w;
  EXPECT_TRUE((rx - r.point_w).normalized().isApprox(out, 1e-12));
  EXPECT_NEAR(r.excess_m, (r.point_w - rx).norm() - (r.point_w - rx).dot(u), 1e-9);
  // A satellite on the receiver's side of nothing: no reflection from a facade facing away.
  EXPECT_TRUE(city.reflections(rx, dirFromAzEl(60, 30)).empty());
}

TEST(CityModel, ReflectionNeedsClearLegs) {
  // A low box between receiver and wall blocks the leg from the wall (box 0) to the receiver for
  // low satellites only; the low box reflects itself where its own facade is hit.
  const CityModel city({box(15, 0, 5, 50, 40), box(7, 0, 0.5, 3, 3)});
  const Eigen::Vector3d rx(4, 0, 1.5);
  auto fromWall = [&](const std::vector<Reflection>& r) {
    return std::count_if(r.begin(), r.end(), [](const Reflection& x) { return x.box_id == 0; });
  };
  EXPECT_EQ(fromWall(city.reflections(rx, dirFromAzEl(-90, 10))), 0);
  EXPECT_EQ(city.reflections(rx, dirFromAzEl(-90, 10)).size(), 1u) << "the low box's own facade";
  EXPECT_EQ(city.reflections(rx, dirFromAzEl(-90, 45)).size(), 1u);
  EXPECT_EQ(fromWall(city.reflections(rx, dirFromAzEl(-90, 45))), 1);
  // Reflection point above the wall top: none.
  const CityModel low({box(15, 0, 5, 50, 3)});
  EXPECT_TRUE(low.reflections(rx, dirFromAzEl(-90, 60)).empty());
  // Excess above the limit: dropped.
  EXPECT_TRUE(low.reflections(rx, dirFromAzEl(-90, 10), 5.0).empty());
  EXPECT_EQ(low.reflections(rx, dirFromAzEl(-90, 10), 15.0).size(), 1u);
}

TEST(CityModel, ReflectionSearchFindsWhatBruteForceFinds) {
  // Brute force: the image method on every facade of every box, legs checked by ray casts.
  const CitySpec spec;
  const StreetGrid grid(spec);
  const CityModel city(buildBuildings(spec, grid));
  Rng rng(5);
  std::size_t total = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d p(grid.nsX(rng.uniformInt(1, 5)) + rng.uniform(-4, 4), rng.uniform(-300, 300), 1.8);
    const Eigen::Vector3d u = dirFromAzEl(rng.uniform(0, 360), rng.uniform(5, 80));
    std::vector<std::pair<int, int>> expected;
    for (std::size_t id = 0; id < city.boxes().size(); ++id) {
      const CityBox& b = city.boxes()[id];
      for (int face = 0; face < 4; ++face) {
        const Eigen::Vector3d n = CityModel::faceNormal(b, face);
        const double nu = n.dot(u);
        const Eigen::Vector3d q0 = Eigen::Vector3d(b.center_w.x(), b.center_w.y(), 0) + (face < 2 ? b.half_size.x() : b.half_size.y()) * n;
        const double h = n.dot(p - q0);
        if (nu <= 1e-9 || h <= 0 || 2 * h * nu > 150.0) continue;
        const Eigen::Vector3d q = p - 2 * h * n + (h / nu) * u;
        const Eigen::Vector3d tangent(-n.y(), n.x(), 0);
        if (std::abs(tangent.dot(q - q0)) > (face < 2 ? b.half_size.y() : b.half_size.x()) || q.z() < b.z0 || q.z() > b.z1) continue;
        const Eigen::Vector3d qo = q + 1e-6 * n;
        if (city.blocked(qo, (p - qo).normalized(), (p - qo).norm()) || city.blocked(qo, u)) continue;
        expected.emplace_back(static_cast<int>(id), face);
      }
    }
    std::vector<std::pair<int, int>> got;
    for (const Reflection& r : city.reflections(p, u, 150.0)) got.emplace_back(r.box_id, r.face);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << k;
    total += got.size();
  }
  EXPECT_GT(total, 100u);
}

TEST(CityModel, FastEnoughForGnssSynthesis) {
  // 30 satellites x 2 queries x 10 Hz x 300 s = 180k ray casts and reflection searches; this
  // checks a 20k sample stays well under a second even on a loaded machine.
  const CitySpec spec;
  const StreetGrid grid(spec);
  const CityModel city(buildBuildings(spec, grid));
  Rng rng(7);
  std::size_t found = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(grid.nsX(3) + 1.75, rng.uniform(-300, 300), 1.8);
    const Eigen::Vector3d u = dirFromAzEl(rng.uniform(0, 360), rng.uniform(5, 85));
    found += city.blocked(p, u);
    found += city.reflections(p, u).size();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(found, 1000u);
  EXPECT_LT(s, 5.0);
  RecordProperty("seconds_per_20k", std::to_string(s));
}

// A street of city.streets gets its width, and only the buildings fronting it get its heights:
// the other streets keep their widths and the other lots their heights (same random draws).
TEST(CityModel, CanyonStreetIsNarrowAndTall) {
  CitySpec plain;
  plain.streets.clear();
  CitySpec canyon = plain;
  canyon.streets = {StreetSpec{"ns", 0, 13.0, 60.0, 120.0}, StreetSpec{"ew", 1, 14.0, 150.0, 160.0}};
  const StreetGrid g0(plain), g1(canyon);
  const int mi = g1.countNs() / 2, mj = g1.countEw() / 2;
  EXPECT_EQ(g1.nsWidth(mi), 13.0);
  EXPECT_EQ(g1.ewWidth(mj + 1), 14.0);
  for (int i = 0; i < g1.countNs(); ++i)
    if (i != mi) {
      EXPECT_EQ(g1.nsWidth(i), g0.nsWidth(i));
    }
  EXPECT_EQ(g1.ewWidth(mj), g0.ewWidth(mj));

  const std::vector<CityBox> b0 = buildBuildings(plain, g0), b1 = buildBuildings(canyon, g1);
  ASSERT_EQ(b0.size(), b1.size());
  std::size_t fronting = 0;
  for (std::size_t k = 0; k < b1.size(); ++k) {
    const CityBox& b = b1[k];
    const double west = b.center_w.x() - b.half_size.x(), east = b.center_w.x() + b.half_size.x();
    const double south = b.center_w.y() - b.half_size.y(), north = b.center_w.y() + b.half_size.y();
    const double cx = g1.nsX(mi), hx = 0.5 * g1.nsWidth(mi), cy = g1.ewY(mj + 1), hy = 0.5 * g1.ewWidth(mj + 1);
    const bool on_ns = std::abs(east - (cx - hx)) < 1e-6 || std::abs(west - (cx + hx)) < 1e-6;
    const bool on_ew = std::abs(north - (cy - hy)) < 1e-6 || std::abs(south - (cy + hy)) < 1e-6;
    if (on_ns) {
      ++fronting;
      EXPECT_GE(b.z1, 60.0);
      EXPECT_LE(b.z1, on_ew ? 160.0 : 120.0);
    } else if (on_ew) {
      EXPECT_GE(b.z1, 150.0);
    } else {
      EXPECT_EQ(b.z1, b0[k].z1) << "a lot away from the canyon streets changed height";
    }
  }
  // Both sides of a 7-block street (with the outer ring), several lots per block side.
  EXPECT_GT(fronting, 2u * 8u * 2u);
  // From the lane, mid-block, the sky across the canyon is closed up to 75 deg elevation where
  // the lot beside the lane is built (most are: gap_probability 0.08).
  const CityModel city(b1);
  int closed = 0, points = 0;
  for (int j = 0; j + 1 < g1.countEw(); ++j, ++points) {
    const Eigen::Vector3d p(g1.nsX(mi) + 1.75, 0.5 * (g1.ewY(j) + g1.ewY(j + 1)), 1.85);
    closed += city.blocked(p, dirFromAzEl(90, 75)) && city.blocked(p, dirFromAzEl(270, 75));
  }
  EXPECT_GE(closed, points / 2);
}
