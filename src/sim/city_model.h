#pragma once
// The static 3D city for line of sight and rendering: boxes (buildings, tunnel walls and roofs)
// in the world frame w (ENU at the scenario origin, ground z_w = 0).
//
// Queries, all in the world frame with unit direction vectors:
//  - blocked(p, d): does the ray p + t d, t > 0, hit any box?
//  - firstHit(p, d): nearest hit: distance, point, outward facade normal, box id.
//  - reflections(p_rx, u_sat): specular reflections on vertical facades of a signal arriving
//    from a satellite at infinity in direction u_sat (receiver -> satellite), by the image
//    method: mirror the receiver in the facade plane (R' = R - 2 ((R - Q0).n) n); the reflected
//    path is the straight line from the satellite to R', hitting the facade at Q = R' + t u_sat
//    with t = ((R - Q0).n) / (n.u_sat) > 0. The reflection is valid if Q lies on the facade and
//    both legs Q -> R and Q -> satellite are clear. Its extra path against the direct path is
//    (R - R').u_sat = 2 ((R - Q0).n)(n.u_sat).
//    Search: Q - R is parallel to u' = u_sat - 2 (u_sat.n) n, the same for every facade with
//    normal n, and the leg R -> Q must be clear, so Q is the first hit of the ray from R along u'.
//    One ray per facade orientation facing the satellite (two in a Manhattan grid) finds every
//    reflection, plus one ray to check the satellite leg.
// A ray starting inside a box hits it at distance 0 (normal -d).
//
// Speed: boxes are binned on a uniform 2D grid of cells; a ray walks the cells it crosses
// (Amanatides-Woo) and stops at the first cell beyond its best hit, or when it rises above the
// tallest box of the city. Thread-safe: the queries do not mutate the model.
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace canyon::sim {

enum class BoxKind : uint8_t { Building, TunnelWall, TunnelRoof };

struct CityBox {
  BoxKind kind = BoxKind::Building;
  Eigen::Vector2d center_w = Eigen::Vector2d::Zero();  ///< m, footprint centre
  Eigen::Vector2d half_size = {10.0, 10.0};            ///< m, along the box's own x and y axes
  double yaw = 0.0;                                    ///< rad, box x axis from east, counter-clockwise
  double z0 = 0.0, z1 = 30.0;                          ///< m, bottom and top
  // Rendering only.
  int texture = 0;       ///< facade texture variant
  double shade = 1.0;    ///< brightness factor
  Eigen::Vector2d texture_offset_m = Eigen::Vector2d::Zero();  ///< m, facade texture shift
};

/// Faces of a box: 0 +x, 1 -x, 2 +y, 3 -y (the facades, in the box axes), 4 top, 5 bottom.
struct RayHit {
  double distance = 0.0;                             ///< m along the ray
  Eigen::Vector3d point_w = Eigen::Vector3d::Zero(); ///< m
  Eigen::Vector3d normal_w = Eigen::Vector3d::Zero();///< outward normal of the face hit
  int box_id = -1;                                   ///< index into boxes()
  int face = -1;
};

struct Reflection {
  int box_id = -1;
  int face = -1;                                      ///< 0..3, a facade
  Eigen::Vector3d point_w = Eigen::Vector3d::Zero();  ///< m, reflection point Q
  Eigen::Vector3d normal_w = Eigen::Vector3d::Zero(); ///< outward facade normal
  double excess_m = 0.0;                              ///< m, extra path against the direct ray
};

class CityModel {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  CityModel() = default;
  explicit CityModel(std::vector<CityBox> boxes, double cell_m = 20.0);

  const std::vector<CityBox>& boxes() const { return boxes_; }
  double maxHeight() const { return max_z_; }

  bool blocked(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w, double max_dist = kInf) const;
  std::optional<RayHit> firstHit(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w,
                                 double max_dist = kInf) const;
  /// Valid facade reflections with excess path up to max_excess_m, sorted by excess.
  std::vector<Reflection> reflections(const Eigen::Vector3d& p_rx_w, const Eigen::Vector3d& u_sat_w,
                                      double max_excess_m = 300.0) const;

  /// Ray against one box: entry distance in [0, max_dist] and face, or nothing.
  static bool intersect(const CityBox& b, const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w,
                        double max_dist, double& t_hit, int& face);
  /// Outward normal of a face in the world frame.
  static Eigen::Vector3d faceNormal(const CityBox& b, int face);

 private:
  template <class Visit>
  void walk(const Eigen::Vector3d& p_w, const Eigen::Vector3d& dir_w, double max_dist, Visit&& visit) const;
  const std::vector<int>& cell(int cx, int cy) const {
    return cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx)];
  }

  std::vector<CityBox> boxes_;
  double cell_m_ = 20.0;
  double x0_ = 0.0, y0_ = 0.0;  // grid corner, m
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;  // box ids per cell
  std::vector<double> cell_top_;         // tallest box top per cell, m
  std::vector<Eigen::Vector2d> normals_; // distinct horizontal facade normals
  double max_z_ = 0.0;
};

}  // namespace canyon::sim
