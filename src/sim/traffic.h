#pragma once
// Other road users: moving vehicles (car, bus, truck, bicycle) in the lanes, pedestrians on the
// sidewalks and on the zebra crossings, parked cars at the kerbs. Each object is a box moving in
// closed form along a line, so its pose at any time costs nothing:
//   along a lane or sidewalk (the whole street length): q = (phase + v t) mod L, p = a + q d;
//   on a zebra crossing, back and forth: q = triangle wave of (phase + v t) over [0, L].
// Lanes (right-hand traffic; lateral offsets from the centre line, road half width h):
//   lane 0 at 1.75 m both ways; lane 1 at 5.25 m when h >= 7; parking at h - 1.1 when there is
//   2.2 m left beside the lanes. Vehicles in one lane share its speed and keep their spacing.
// Objects that would come within reach of the ego vehicle during the run, or into tunnel walls,
// are dropped, so nothing drives through the camera. Vehicles of different lanes may overlap in
// crossings (no traffic lights are simulated).
//
// Object ids are 1..N in generation order (the label masks use them; 0 is the static scene).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/city_model.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"
#include "sim/trajectory.h"

namespace canyon::sim {

enum class ObjectClass : uint8_t { Car, Bus, Truck, Bicycle, Person };
inline constexpr int kObjectClasses = 5;

/// COCO class name ("car", "bus", "truck", "bicycle", "person").
const char* cocoName(ObjectClass c);
/// COCO-80 index in darknet order (person 0, bicycle 1, car 2, bus 5, truck 7).
int cocoId(ObjectClass c);

struct ObjectPose {
  Eigen::Vector2d center_w = Eigen::Vector2d::Zero();  ///< m, footprint centre
  double yaw = 0.0;                                    ///< rad, heading from east
};

struct TrafficObject {
  uint16_t id = 0;
  ObjectClass cls = ObjectClass::Car;
  bool moving = false;
  Eigen::Vector3d size = {4.4, 1.8, 1.5};  ///< m: length (along the heading), width, height
  Eigen::Vector2d a_w = Eigen::Vector2d::Zero();    ///< m, start of the line
  Eigen::Vector2d dir_w = Eigen::Vector2d::UnitX(); ///< unit direction of the line
  double length_m = 0.0;   ///< m, line length
  double phase_m = 0.0;    ///< m, position at t = 0
  double speed_mps = 0.0;  ///< m/s
  bool ping_pong = false;  ///< back and forth instead of wrapping round
  // Appearance.
  int variant = 0;
  double shade = 1.0;
  Eigen::Vector3d tint = Eigen::Vector3d::Ones();  ///< BGR factors (colour images)

  ObjectPose at(double t) const;
};

class Traffic {
 public:
  Traffic() = default;
  Traffic(const TrafficSpec& spec, const StreetGrid& grid, const CityModel& city, const VehicleTrajectory& ego,
          double duration_s);
  const std::vector<TrafficObject>& objects() const { return objects_; }

 private:
  std::vector<TrafficObject> objects_;
};

}  // namespace canyon::sim
