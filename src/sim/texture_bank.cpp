#include "sim/texture_bank.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "sim/city_builder.h"
#include "sim/texture_paint.h"

namespace canyon::sim {

Texture TextureBank::make(const cv::Mat& bgr, const cv::Mat& alpha) const {
  Texture t(bgr, alpha);
  return color_ ? t : t.toGray();
}

TextureBank::TextureBank(const StreetGrid& grid, const std::string& cutout_dir, bool color, uint64_t seed)
    : color_(color), n_ns_(grid.countNs()) {
  Rng rng(deriveSeed(seed, "textures"));
  for (int v = 0; v < kFacadeVariants; ++v) facades_.push_back(make(paintFacade(v, rng)));
  roof_ = make(paintRoof(rng));
  plaza_ = make(paintPlaza(rng));
  sidewalk_ = make(paintSidewalk(rng));
  terrain_ = make(paintTerrain(rng));
  tunnel_wall_ = make(paintTunnelWall(rng));
  tunnel_roof_ = make(paintTunnelRoof(rng));
  auto lane1 = [](double half) { return half - 3.5 >= 3.5; };
  for (int i = 0; i < grid.countNs(); ++i)
    roads_ns_.push_back(make(paintRoad(grid.nsRoadHalf(i), lane1(grid.nsRoadHalf(i)), rng)));
  for (int j = 0; j < grid.countEw(); ++j)
    roads_ew_.push_back(make(paintRoad(grid.ewRoadHalf(j), lane1(grid.ewRoadHalf(j)), rng)));
  for (int j = 0; j < grid.countEw(); ++j)
    for (int i = 0; i < grid.countNs(); ++i)
      crossings_.push_back(make(paintCrossing(2.0 * grid.nsRoadHalf(i), 2.0 * grid.ewRoadHalf(j), rng)));
  for (int c = 0; c < kObjectClasses; ++c) {
    for (int v = 0; v < kObjectVariants; ++v) {
      const auto cls = static_cast<ObjectClass>(c);
      ObjectSet s;
      cv::Mat bgr, alpha, flipped, flipped_alpha;
      paintObject(cls, ObjectFace::Side, rng, bgr, alpha);
      s.side_left = make(bgr, alpha);
      cv::flip(bgr, flipped, 1);
      if (!alpha.empty()) cv::flip(alpha, flipped_alpha, 1);
      s.side_right = make(flipped, flipped_alpha);
      paintObject(cls, ObjectFace::Front, rng, bgr, alpha);
      s.front = make(bgr, alpha);
      paintObject(cls, ObjectFace::Back, rng, bgr, alpha);
      s.back = make(bgr, alpha);
      paintObject(cls, ObjectFace::Top, rng, bgr, alpha);
      s.top = make(bgr, alpha);
      objects_[static_cast<std::size_t>(c)].push_back(std::move(s));
    }
  }
  if (!cutout_dir.empty()) loadCutouts(cutout_dir);
}

void TextureBank::loadCutouts(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError(dir, 0, "traffic.cutout_dir is not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());  // directory order is not deterministic
  for (int c = 0; c < kObjectClasses; ++c) {
    const std::string name = cocoName(static_cast<ObjectClass>(c));
    std::vector<ObjectSet> sets;
    for (const auto& f : files) {
      if (f.filename().string().rfind(name, 0) != 0) continue;
      cv::Mat img = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
      if (img.empty() || img.depth() != CV_8U) throw InputError(f.string(), 0, "cannot read the cutout as 8-bit PNG");
      cv::Mat bgr, alpha;
      if (img.channels() == 4) {
        std::vector<cv::Mat> ch;
        cv::split(img, ch);
        alpha = ch[3];
        cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2]}, bgr);
      } else if (img.channels() == 1) {
        cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
      } else {
        bgr = img;
      }
      const cv::Size size(nextPow2(std::min(bgr.cols, 512)), nextPow2(std::min(bgr.rows, 512)));
      cv::resize(bgr, bgr, size, 0, 0, cv::INTER_AREA);
      if (!alpha.empty()) cv::resize(alpha, alpha, size, 0, 0, cv::INTER_AREA);
      ObjectSet s;
      const ObjectSet& base = objects_[static_cast<std::size_t>(c)][sets.size() % kObjectVariants];
      s.front = base.front, s.back = base.back, s.top = base.top;
      s.side_left = make(bgr, alpha);
      cv::Mat fb, fa;
      cv::flip(bgr, fb, 1);
      if (!alpha.empty()) cv::flip(alpha, fa, 1);
      s.side_right = make(fb, fa);
      if (static_cast<ObjectClass>(c) == ObjectClass::Person) s.front = s.side_left, s.back = s.side_right;
      sets.push_back(std::move(s));
    }
    if (!sets.empty()) objects_[static_cast<std::size_t>(c)] = std::move(sets);
  }
}

ObjectTextures TextureBank::object(ObjectClass cls, int variant) const {
  const auto& sets = objects_[static_cast<std::size_t>(cls)];
  const ObjectSet& s = sets[static_cast<std::size_t>(variant) % sets.size()];
  return {&s.side_left, &s.side_right, &s.front, &s.back, &s.top};
}

}  // namespace canyon::sim
