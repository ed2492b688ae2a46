#include "vision/segmenter_tiling.h"

#include <algorithm>
#include <cmath>

namespace canyon::vision {

SegmenterTiling planSegmenterTiles(cv::Size image, cv::Size input, double max_stretch) {
  SegmenterTiling t;
  const double image_aspect = static_cast<double>(image.width) / image.height;
  const double input_aspect = static_cast<double>(input.width) / input.height;
  const double mismatch = std::max(image_aspect / input_aspect, input_aspect / image_aspect);
  if (max_stretch <= 1.0 || mismatch <= max_stretch) {
    t.tiles = {cv::Rect(cv::Point(0, 0), image)};
    t.canvas = input;
    t.scale_x = static_cast<double>(input.width) / image.width;
    t.scale_y = static_cast<double>(input.height) / image.height;
    t.own_begin = {0};
    t.own_end = {input.width};
    return t;
  }
  t.vertical = image_aspect < input_aspect;
  // Along the tiling axis: image extent, tile extent (from the other axis at the input's aspect).
  const int extent = t.vertical ? image.height : image.width;
  const int tile = std::max(1, static_cast<int>(std::lround(t.vertical ? image.width / input_aspect
                                                                       : image.height * input_aspect)));
  const int n = (extent + tile - 1) / tile;
  t.scale_x = static_cast<double>(input.width) / (t.vertical ? image.width : tile);
  t.scale_y = static_cast<double>(input.height) / (t.vertical ? tile : image.height);
  t.canvas = {static_cast<int>(std::lround(image.width * t.scale_x)),
              static_cast<int>(std::lround(image.height * t.scale_y))};
  const double along_scale = t.vertical ? t.scale_y : t.scale_x;
  const int canvas_extent = t.vertical ? t.canvas.height : t.canvas.width;
  std::vector<int> start(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {  // evenly spread, first at 0, last flush with the far edge
    const auto s = static_cast<std::size_t>(i);
    start[s] = n == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (extent - tile) / (n - 1)));
    t.tiles.push_back(t.vertical ? cv::Rect(0, start[s], image.width, tile) : cv::Rect(start[s], 0, tile, image.height));
  }
  for (int i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    // Boundary between neighbours: halfway through their overlap.
    const double lo = i == 0 ? 0.0 : 0.5 * (start[s] + start[s - 1] + tile);
    const double hi = i == n - 1 ? extent : 0.5 * (start[s + 1] + start[s] + tile);
    t.own_begin.push_back(std::clamp(static_cast<int>(std::lround(lo * along_scale)), 0, canvas_extent));
    t.own_end.push_back(std::clamp(static_cast<int>(std::lround(hi * along_scale)), 0, canvas_extent));
  }
  return t;
}

}  // namespace canyon::vision
