#pragma once
// Decoders from raw network outputs to candidate boxes in network-input pixels, one per model
// family, as pure functions over tensor views so that they can be tested on synthetic tensors.
// Each emits at most one candidate (its best class) per output row / grid cell, and only when
// that class's score reaches `conf`. Formulas from models/SOURCES.md.
#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector_common.h"

namespace canyon::vision {

/// A 2-D float tensor seen as rows x cols, element (r, c) at data[r * row_step + c * col_step];
/// the same decoder then reads row-major (N, C) and channel-major (C, N) exports.
struct TensorView {
  const float* data = nullptr;
  int rows = 0;
  int cols = 0;
  std::size_t row_step = 0;
  std::size_t col_step = 1;

  float at(int r, int c) const {
    return data[static_cast<std::size_t>(r) * row_step + static_cast<std::size_t>(c) * col_step];
  }
  /// Contiguous (rows, cols) storage read as is, or transposed: storage (cols, rows) read as
  /// rows x cols.
  static TensorView rowMajor(const float* data, int rows, int cols);
  static TensorView channelMajor(const float* data, int rows, int cols);
};

/// Darknet region output (OpenCV): rows [cx, cy, w, h normalised to the input, objectness,
/// class scores already multiplied by objectness]; score = best class score.
void decodeDarknet(const TensorView& rows, cv::Size input, float conf, std::vector<Candidate>& out);

/// YOLOv5 export: rows [cx, cy, w, h in input pixels, objectness, class scores]; score = obj x cls.
void decodeYoloV5(const TensorView& rows, float conf, std::vector<Candidate>& out);

/// YOLOv8 export: rows [cx, cy, w, h in input pixels, class scores] (no objectness).
void decodeYoloV8(const TensorView& rows, float conf, std::vector<Candidate>& out);

/// Strides of the anchor-free YOLO grids (YOLOX, YOLOv8) and their total cell count.
inline constexpr int kYoloStrides[] = {8, 16, 32};
int yoloGridCells(cv::Size input);

/// YOLOX raw head: rows = grid cells of strides 8, 16, 32 (row-major each), [dx, dy, log w,
/// log h, objectness, class scores] with the scores already sigmoided: cx = (dx + gx) s,
/// w = exp(log w) s; score = obj x cls.
void decodeYoloX(const TensorView& rows, cv::Size input, float conf, std::vector<Candidate>& out);

/// FastestDet: rows = cells of one grid_w x grid_h grid (row-major), [obj, tx, ty, tw, th, class
/// scores]: cx = (tanh(tx) + gx) / grid_w, w = sigmoid(tw) (normalised); score = obj x cls.
void decodeFastestDet(const TensorView& rows, int grid_w, int grid_h, cv::Size input, float conf,
                      std::vector<Candidate>& out);

/// One stride of NanoDet's GFL head: class scores (cells x classes, sigmoided) and box
/// regression (cells x 4 * bins: left, top, right, bottom, each a distribution over bins).
struct NanoDetLevel {
  TensorView cls;
  TensorView reg;
  int stride = 0;
  int grid_w = 0;
};

/// Each side's distance = stride x expectation of softmax(bins) from the cell centre
/// (col * stride + (stride - 1) / 2, likewise for rows).
void decodeNanoDet(const std::vector<NanoDetLevel>& levels, float conf, std::vector<Candidate>& out);

}  // namespace canyon::vision
