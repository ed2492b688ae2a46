#pragma once
// Scan-line rasteriser of textured convex polygons with a z-buffer, on an undistorted pinhole
// canvas. A planar face maps canvas pixels to texels by a homography: with M = D G, where
// G = (K [e_u e_v o])^-1 for the face's axes e_u, e_v and corner o in the camera frame and D the
// texel scale and offset,
//   (S, T, W) = M (u, v, 1),  texel (s, t) = (S / W, T / W),  W = 1 / depth,
// so each pixel costs one division. The z-buffer holds W (larger is nearer; 0 is the sky).
// Pixel centres are at integer coordinates; a pixel is covered when its centre lies in
// [x_left, x_right) of its row (no gaps or double cover on shared edges). The mip level of a
// pixel comes from the texel footprint |d(s, t)/d(u, v)|, rounded in log2.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/texture.h"

namespace canyon::sim {

struct Canvas {
  cv::Mat image;      ///< CV_8UC1 or CV_8UC3
  cv::Mat inv_depth;  ///< CV_32F, 1 / depth in 1/m; 0 where nothing was drawn
  cv::Mat label;      ///< CV_16U, object id (0: static scene or sky)
  /// Optional: per row, the first and last column anything reads (others are not drawn).
  std::vector<int> row_lo, row_hi;
};

struct RasterFace {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();  ///< canvas pixel -> (S, T, W)
  const Texture* tex = nullptr;
  std::array<float, 3> gain = {1.0f, 1.0f, 1.0f};  ///< brightness per channel (B, G, R)
  uint16_t label = 0;
  std::array<Eigen::Vector2d, 16> poly;  ///< canvas polygon, convex
  int n = 0;
  double near_depth = 0.0;  ///< m, for front-to-back ordering
};

/// Draws one face into the canvas (the texture's channel count must match the image's).
void rasterize(const RasterFace& f, Canvas& canvas);

}  // namespace canyon::sim
