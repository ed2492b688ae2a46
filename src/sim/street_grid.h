#pragma once
// The street network of the simulated city: a Manhattan grid. Street i of the north-south set
// runs along x_w = nsX(i), street j of the east-west set along y_w = ewY(j); the middle street of
// each set passes through the origin, so the origin is a crossing. Widths are facade to facade
// (the sidewalks included) and drawn from the city seed. Blocks fill the space between streets
// and one ring of blocks beyond the outermost streets, so every street has buildings on both
// sides.
#include <vector>

#include <Eigen/Core>

#include "sim/scenario.h"

namespace canyon::sim {

/// An axis-aligned rectangle in the ground plane, m.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

class StreetGrid {
 public:
  StreetGrid() = default;
  explicit StreetGrid(const CitySpec& city);

  int countNs() const { return static_cast<int>(ns_x_.size()); }
  int countEw() const { return static_cast<int>(ew_y_.size()); }
  double nsX(int i) const { return ns_x_[static_cast<std::size_t>(i)]; }
  double ewY(int j) const { return ew_y_[static_cast<std::size_t>(j)]; }
  double nsWidth(int i) const { return ns_w_[static_cast<std::size_t>(i)]; }
  double ewWidth(int j) const { return ew_w_[static_cast<std::size_t>(j)]; }
  double sidewalk() const { return sidewalk_; }
  /// Kerb to centre line of a street, m.
  double nsRoadHalf(int i) const { return nsWidth(i) / 2 - sidewalk_; }
  double ewRoadHalf(int j) const { return ewWidth(j) / 2 - sidewalk_; }
  Eigen::Vector2d crossing(int i, int j) const { return {nsX(i), ewY(j)}; }

  /// The built-up area (outer edge of the outer ring of blocks).
  const Rect& extent() const { return extent_; }
  /// Blocks between the facade lines of the surrounding streets.
  const std::vector<Rect>& blocks() const { return blocks_; }

  /// Index of the nearest north-south / east-west street to a coordinate.
  int nearestNs(double x) const;
  int nearestEw(double y) const;

 private:
  std::vector<double> ns_x_, ns_w_, ew_y_, ew_w_;
  double sidewalk_ = 3.0;
  Rect extent_;
  std::vector<Rect> blocks_;
};

}  // namespace canyon::sim
