#include "sim/traffic.h"

#include <algorithm>
#include <cmath>

#include "sim/random.h"

namespace canyon::sim {
namespace {

// One street as a centre line across the whole grid, with its crossings.
struct StreetLine {
  Eigen::Vector2d c0, c1;  // ends of the centre line
  double width = 0.0, road_half = 0.0;
  std::vector<std::pair<double, double>> crossings;  // along-line position, half size
};

std::vector<StreetLine> streetLines(const StreetGrid& g) {
  std::vector<StreetLine> out;
  const Rect& e = g.extent();
  for (int i = 0; i < g.countNs(); ++i) {
    StreetLine s{{g.nsX(i), e.y0}, {g.nsX(i), e.y1}, g.nsWidth(i), g.nsRoadHalf(i), {}};
    for (int j = 0; j < g.countEw(); ++j) s.crossings.emplace_back(g.ewY(j) - e.y0, g.ewRoadHalf(j));
    out.push_back(s);
  }
  for (int j = 0; j < g.countEw(); ++j) {
    StreetLine s{{e.x0, g.ewY(j)}, {e.x1, g.ewY(j)}, g.ewWidth(j), g.ewRoadHalf(j), {}};
    for (int i = 0; i < g.countNs(); ++i) s.crossings.emplace_back(g.nsX(i) - e.x0, g.nsRoadHalf(i));
    out.push_back(s);
  }
  return out;
}

Eigen::Vector2d rightOf(const Eigen::Vector2d& d) { return {d.y(), -d.x()}; }

Eigen::Vector3d classSize(ObjectClass c, Rng& rng) {
  const double k = rng.uniform(0.92, 1.08);
  switch (c) {
    case ObjectClass::Car: return {4.4 * k, 1.8 * std::sqrt(k), 1.5 * rng.uniform(0.95, 1.1)};
    case ObjectClass::Bus: return {11.5 * k, 2.5, 3.2};
    case ObjectClass::Truck: return {7.5 * k, 2.4, 3.4 * rng.uniform(0.9, 1.05)};
    case ObjectClass::Bicycle: return {1.8, 0.6, 1.7 * rng.uniform(0.95, 1.05)};
    case ObjectClass::Person: return {0.55, 0.5 * rng.uniform(0.9, 1.1), 1.72 * rng.uniform(0.92, 1.08)};
  }
  return {1, 1, 1};
}

// Oriented rectangles overlap (separating axis test).
bool overlap(const Eigen::Vector2d& ca, double yaw_a, const Eigen::Vector2d& ha, const Eigen::Vector2d& cb,
             double yaw_b, const Eigen::Vector2d& hb) {
  const Eigen::Vector2d ax[4] = {{std::cos(yaw_a), std::sin(yaw_a)}, {-std::sin(yaw_a), std::cos(yaw_a)},
                                 {std::cos(yaw_b), std::sin(yaw_b)}, {-std::sin(yaw_b), std::cos(yaw_b)}};
  const Eigen::Vector2d d = cb - ca;
  for (const auto& n : ax) {
    const double ra = ha.x() * std::abs(ax[0].dot(n)) + ha.y() * std::abs(ax[1].dot(n));
    const double rb = hb.x() * std::abs(ax[2].dot(n)) + hb.y() * std::abs(ax[3].dot(n));
    if (std::abs(d.dot(n)) > ra + rb) return false;
  }
  return true;
}

struct EgoSample {
  Eigen::Vector2d c;
  double yaw;
};

class Placer {
 public:
  Placer(const std::vector<EgoSample>& ego, double dt, const CityModel& city) : ego_(ego), dt_(dt) {
    for (const CityBox& b : city.boxes())
      if (b.kind == BoxKind::TunnelWall) walls_.push_back(b);
  }
  /// True when the object stays clear of the ego vehicle and the tunnel walls.
  bool clear(const TrafficObject& o) const {
    const Eigen::Vector2d h = 0.5 * o.size.head<2>();
    const double r_obj = h.norm();
    for (std::size_t k = 0; k < ego_.size(); ++k) {
      const ObjectPose p = o.at(static_cast<double>(k) * dt_);
      const EgoSample& e = ego_[k];
      if ((p.center_w - e.c).norm() < r_obj + 4.5 &&
          overlap(e.c, e.yaw, kEgoHalf, p.center_w, p.yaw, h))
        return false;
      for (const CityBox& w : walls_)
        if ((p.center_w - w.center_w).norm() < r_obj + w.half_size.norm() &&
            overlap(w.center_w, w.yaw, w.half_size, p.center_w, p.yaw, h))
          return false;
    }
    return true;
  }

 private:
  // The ego vehicle's footprint, 4.6 m x 1.9 m, centred 0.8 m ahead of the IMU, plus 0.5 m margin.
  inline static const Eigen::Vector2d kEgoHalf{2.8, 1.45};
  const std::vector<EgoSample>& ego_;
  double dt_;
  std::vector<CityBox> walls_;
};

}  // namespace

const char* cocoName(ObjectClass c) {
  switch (c) {
    case ObjectClass::Car: return "car";
    case ObjectClass::Bus: return "bus";
    case ObjectClass::Truck: return "truck";
    case ObjectClass::Bicycle: return "bicycle";
    case ObjectClass::Person: return "person";
  }
  return "car";
}

int cocoId(ObjectClass c) {
  switch (c) {
    case ObjectClass::Person: return 0;
    case ObjectClass::Bicycle: return 1;
    case ObjectClass::Car: return 2;
    case ObjectClass::Bus: return 5;
    case ObjectClass::Truck: return 7;
  }
  return 2;
}

ObjectPose TrafficObject::at(double t) const {
  ObjectPose p;
  p.yaw = std::atan2(dir_w.y(), dir_w.x());
  if (length_m <= 0.0) {
    p.center_w = a_w;
    return p;
  }
  double q = phase_m + speed_mps * t;
  if (ping_pong) {
    q = std::fmod(q, 2.0 * length_m);
    if (q < 0) q += 2.0 * length_m;
    if (q > length_m) q = 2.0 * length_m - q, p.yaw += 3.14159265358979323846;
  } else {
    q = std::fmod(q, length_m);
    if (q < 0) q += length_m;
  }
  p.center_w = a_w + q * dir_w;
  return p;
}

Traffic::Traffic(const TrafficSpec& spec, const StreetGrid& grid, const CityModel& city, const VehicleTrajectory& ego,
                 double duration_s) {
  constexpr double kDt = 0.2;
  std::vector<EgoSample> ego_samples;
  for (double t = 0.0; t <= duration_s + 1e-9; t += kDt) {
    const BodyState b = ego.at(t);
    const double yaw = std::atan2(b.R_w_b(1, 0), b.R_w_b(0, 0));
    ego_samples.push_back({b.p_w_b.head<2>() + 0.8 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), yaw});
  }
  const Placer placer(ego_samples, kDt, city);
  Rng rng(deriveSeed(spec.seed, "traffic"));
  auto add = [&](TrafficObject o) {
    o.variant = rng.uniformInt(0, 3);
    o.shade = rng.uniform(0.6, 1.2);
    o.tint = {rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0)};
    if (!placer.clear(o) || objects_.size() >= 65000) return;
    o.id = static_cast<uint16_t>(objects_.size() + 1);
    objects_.push_back(o);
  };
  auto count = [&](double per_km, double len) {
    return static_cast<int>(std::floor(per_km * len / 1000.0 + rng.uniform()));
  };
  const double mixed = std::max(1e-9, 1.0 - spec.bicycle_fraction);
  auto vehicleClass = [&]() {
    const double u = rng.uniform() * mixed;
    if (u < spec.bus_fraction) return ObjectClass::Bus;
    if (u < spec.bus_fraction + spec.truck_fraction) return ObjectClass::Truck;
    return ObjectClass::Car;
  };
  auto inCrossing = [](const StreetLine& s, double q, double margin) {
    for (const auto& [c, half] : s.crossings)
      if (std::abs(q - c) < half + margin) return true;
    return false;
  };

  for (const StreetLine& s : streetLines(grid)) {
    const double len = (s.c1 - s.c0).norm();
    const double avail = s.road_half - 3.5;  // beside lane 0
    const bool lane1 = avail >= 3.5;
    const bool parking = avail - (lane1 ? 3.5 : 0.0) >= 2.2;
    for (int sense : {1, -1}) {
      const Eigen::Vector2d d = sense * (s.c1 - s.c0) / len;
      const Eigen::Vector2d a0 = sense > 0 ? s.c0 : s.c1;
      auto lineObject = [&](ObjectClass cls, double lateral, double speed, double phase) {
        TrafficObject o;
        o.cls = cls, o.moving = speed > 0.0, o.size = classSize(cls, rng);
        o.a_w = a0 + lateral * rightOf(d), o.dir_w = d, o.length_m = len, o.phase_m = phase, o.speed_mps = speed;
        return o;
      };
      // Moving vehicles: one speed per lane, evenly spaced with jitter.
      for (double lateral : lane1 ? std::vector<double>{1.75, 5.25} : std::vector<double>{1.75}) {
        const int n = std::min(count(spec.vehicles_per_km * (1.0 - spec.bicycle_fraction), len),
                               static_cast<int>(len / 16.0));
        const double v = rng.uniform(spec.vehicle_speed_min_mps, spec.vehicle_speed_max_mps);
        const double gap = n > 0 ? len / n : len, start = rng.uniform(0.0, len);
        for (int k = 0; k < n; ++k)
          add(lineObject(vehicleClass(), lateral, v, start + k * gap + rng.uniform(0.0, 0.25 * gap)));
      }
      // Bicycles near the kerb side of the outer lane.
      const int nb = count(spec.vehicles_per_km * spec.bicycle_fraction, len);
      for (int k = 0; k < nb; ++k)
        add(lineObject(ObjectClass::Bicycle, (lane1 ? 5.25 : 1.75) + 1.35, rng.uniform(3.0, 6.0),
                       rng.uniform(0.0, len)));
      // Parked cars at the kerb, not in crossings.
      if (parking) {
        std::vector<double> at;
        const int np = count(spec.parked_per_km, len);
        for (int k = 0; k < np; ++k) at.push_back(rng.uniform(0.0, len));
        std::sort(at.begin(), at.end());
        double last = -1e9;
        for (double q : at) {
          const double qs = sense > 0 ? q : len - q;  // along s.c0 -> s.c1
          if (q - last < 6.5 || inCrossing(s, qs, 6.0)) continue;
          last = q;
          TrafficObject o = lineObject(ObjectClass::Car, s.road_half - 1.1, 0.0, 0.0);
          o.a_w = a0 + q * d + (s.road_half - 1.1) * rightOf(d), o.length_m = 0.0;
          add(o);
        }
      }
      // Pedestrians on the sidewalk, both ways.
      if (s.width / 2 - s.road_half > 1.2) {
        const int nw = count(spec.pedestrians_per_km, len);
        for (int k = 0; k < nw; ++k) {
          const double lateral = s.width / 2 - rng.uniform(0.6, s.width / 2 - s.road_half - 0.6);
          add(lineObject(ObjectClass::Person, lateral,
                         rng.uniform(spec.pedestrian_speed_min_mps, spec.pedestrian_speed_max_mps),
                         rng.uniform(0.0, len)));
        }
      }
    }
    // Zebra crossings across this street, one band on each side of every crossing (a band sits
    // inside the crossing square, 0.5..3.5 m from its edge).
    const Eigen::Vector2d along = (s.c1 - s.c0) / len, across = rightOf(along);
    for (const auto& [c, half] : s.crossings) {
      for (int side : {1, -1}) {
        const double band = c + side * (half - 2.0);
        if (half < 3.0) continue;
        const int n = count(3.0 * spec.pedestrians_per_km, 2.0 * s.road_half + 2.0);
        for (int k = 0; k < n; ++k) {
          TrafficObject o;
          o.cls = ObjectClass::Person, o.moving = true, o.size = classSize(ObjectClass::Person, rng);
          const double q = band + rng.uniform(-1.0, 1.0);
          o.a_w = s.c0 + q * along - (s.road_half + 1.0) * across;
          o.dir_w = across, o.length_m = 2.0 * s.road_half + 2.0, o.ping_pong = true;
          o.speed_mps = rng.uniform(spec.pedestrian_speed_min_mps, spec.pedestrian_speed_max_mps);
          o.phase_m = rng.uniform(0.0, 2.0 * o.length_m);
          add(o);
        }
      }
    }
  }
}

}  // namespace canyon::sim
