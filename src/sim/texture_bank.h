#pragma once
// All textures of a simulated city, built once (about a second) and shared read-only by the
// render threads: facade variants, roofs, ground (plazas, sidewalks, one road picture per street,
// one crossing picture per crossing, terrain), tunnel, and the faces of each object class.
//
// Optional cutouts: when traffic.cutout_dir is set, every `<dir>/<coco name>*.png` (sorted by
// name; with an alpha channel for the outline) replaces the procedural side pictures of that
// class (and the front/back pictures of people), so that a real COCO detector fires on them.
#include <array>
#include <string>
#include <vector>

#include "sim/street_grid.h"
#include "sim/texture.h"
#include "sim/traffic.h"

namespace canyon::sim {

struct ObjectTextures {
  const Texture* side_left = nullptr;   ///< front at the left of the picture
  const Texture* side_right = nullptr;  ///< mirrored
  const Texture* front = nullptr;
  const Texture* back = nullptr;
  const Texture* top = nullptr;         ///< columns along the length
};

class TextureBank {
 public:
  static constexpr int kObjectVariants = 2;

  TextureBank(const StreetGrid& grid, const std::string& cutout_dir, bool color, uint64_t seed);

  const Texture& facade(int variant) const { return facades_[static_cast<std::size_t>(variant) % facades_.size()]; }
  const Texture& roof() const { return roof_; }
  const Texture& plaza() const { return plaza_; }
  const Texture& sidewalk() const { return sidewalk_; }
  const Texture& terrain() const { return terrain_; }
  const Texture& tunnelWall() const { return tunnel_wall_; }
  const Texture& tunnelRoof() const { return tunnel_roof_; }
  /// Road picture of north-south street i (ns) or east-west street j.
  const Texture& road(bool ns, int index) const {
    return (ns ? roads_ns_ : roads_ew_)[static_cast<std::size_t>(index)];
  }
  const Texture& crossing(int i, int j) const {
    return crossings_[static_cast<std::size_t>(j) * static_cast<std::size_t>(n_ns_) + static_cast<std::size_t>(i)];
  }
  ObjectTextures object(ObjectClass cls, int variant) const;
  bool color() const { return color_; }

 private:
  struct ObjectSet {
    Texture side_left, side_right, front, back, top;
  };
  Texture make(const cv::Mat& bgr, const cv::Mat& alpha = cv::Mat()) const;
  void loadCutouts(const std::string& dir);

  bool color_;
  int n_ns_ = 0;
  std::vector<Texture> facades_, roads_ns_, roads_ew_, crossings_;
  Texture roof_, plaza_, sidewalk_, terrain_, tunnel_wall_, tunnel_roof_;
  std::array<std::vector<ObjectSet>, kObjectClasses> objects_;
};

}  // namespace canyon::sim
