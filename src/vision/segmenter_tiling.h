#pragma once
// How a segmenter with a fixed input aspect ratio (ENet: 2:1, trained on Cityscapes) looks at
// an image of another shape. Stretching a portrait photo into a 2:1 input distorts people and
// buses beyond recognition, so beyond a tolerable stretch the image is covered by overlapping
// tiles of the input's aspect ratio, each scaled uniformly, and their label maps are joined
// on a common canvas (each canvas pixel from the tile whose centre is nearest along the
// tiling axis).
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::vision {

struct SegmenterTiling {
  std::vector<cv::Rect> tiles;  ///< image pixels, each resized to the network input
  cv::Size canvas;              ///< size of the joined label map
  double scale_x = 1.0;         ///< canvas pixels per image pixel
  double scale_y = 1.0;
  /// Canvas pixels [own_begin[i], own_end[i]) along the tiling axis come from tile i.
  std::vector<int> own_begin;
  std::vector<int> own_end;
  bool vertical = false;        ///< tiles stacked top to bottom (image narrower than the input)
};

/// One stretched tile when the aspect ratios differ by at most `max_stretch` (a factor >= 1;
/// values <= 1 stretch always), else as few overlapping tiles of the input's aspect as cover it.
SegmenterTiling planSegmenterTiles(cv::Size image, cv::Size input, double max_stretch);

}  // namespace canyon::vision
