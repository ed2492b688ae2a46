#pragma once
// What the cameras see, as textured rectangles in the world frame: facades and roofs of the
// boxes, the tiled ground (blocks, roads with markings, sidewalks, crossings with zebras, and a
// wide terrain around the city 5 cm lower), and at any time the faces of the traffic objects.
// Lighting is a fixed sun: brightness = shade (0.55 + 0.45 max(0, n . sun)).
//
// Texture layout of a facade seen from outside: u to the viewer's right, v down from the top
// edge; texture (s, t) = (s0 + su a, t0 + sv b) for the point o + a e_u + b e_v.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/texture_bank.h"
#include "sim/world.h"

namespace canyon::sim {

struct SceneQuad {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();       ///< m, corner
  Eigen::Vector3d eu = Eigen::Vector3d::UnitX();     ///< unit axis along the first side
  Eigen::Vector3d ev = Eigen::Vector3d::UnitY();     ///< unit axis along the second side
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();      ///< outward normal: drawn only from this side
  double lu = 1.0, lv = 1.0;                         ///< m, side lengths
  const Texture* tex = nullptr;
  double s0 = 0.0, t0 = 0.0;                         ///< texels at the corner
  double su = 1.0, sv = 1.0;                         ///< texels per metre along e_u, e_v
  std::array<float, 3> gain = {1.0f, 1.0f, 1.0f};
  uint16_t label = 0;
};

class Scene {
 public:
  Scene(const World& world, const TextureBank& textures);

  const std::vector<SceneQuad>& staticQuads() const { return static_; }
  /// Extra static faces (calibration targets, test markers); their textures must outlive the scene.
  void addStatic(const SceneQuad& q) { static_.push_back(q); }
  /// Faces of the traffic objects at time t within range_m of p_w (appended).
  void objectQuads(double t, const Eigen::Vector3d& p_w, double range_m, std::vector<SceneQuad>& out) const;
  /// Brightness of a surface with normal n_w.
  double light(const Eigen::Vector3d& n_w) const;

 private:
  void addBox(const CityBox& b);
  void addGround();
  void add(const Eigen::Vector3d& o, const Eigen::Vector3d& eu, double lu, const Eigen::Vector3d& ev, double lv,
           const Eigen::Vector3d& n, const Texture& tex, double s0, double t0, double su, double sv, double gain);

  const World& world_;
  const TextureBank& tex_;
  Eigen::Vector3d sun_w_;
  std::vector<SceneQuad> static_;
};

}  // namespace canyon::sim
