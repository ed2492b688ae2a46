#pragma once
// Recognising an ONNX detector from its tensors: the input size from the model file (OpenCV 4.6
// does not expose it before a forward pass) and the output layout from the output shapes.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::vision {

enum class OnnxLayout {
  kYoloV5,      ///< (1, N, 5 + C) decoded rows with objectness, N = 3 anchors x grid cells
  kYoloV8,      ///< (1, 4 + C, N) decoded, channel-major, no objectness
  kYoloX,       ///< (1, N, 5 + C) raw grid offsets, N = cells of strides 8, 16, 32
  kFastestDet,  ///< (G*G, 5 + C) row-major or (1, 5 + C, G, G) channel-major
  kNanoDet,     ///< per stride: (N, C) class scores and (N, 4 * bins) regression
};
const char* layoutName(OnnxLayout layout);

struct NanoDetPair {
  std::size_t cls_output = 0;  ///< index into the outputs
  std::size_t reg_output = 0;
  int stride = 0;
  int grid_w = 0;
};

struct OnnxLayoutInfo {
  OnnxLayout layout = OnnxLayout::kYoloV5;
  bool channel_major = false;  ///< single output stored as (values, rows): read transposed
  int grid_w = 0;              ///< FastestDet grid
  int grid_h = 0;
  std::vector<NanoDetPair> nanodet;  ///< sorted by stride
};

/// Layout of outputs with the given shapes (leading 1s already removed, see squeezedShape) for
/// a model with `num_classes` classes and this input size; nullopt if none fits.
std::optional<OnnxLayoutInfo> classifyOnnxOutputs(const std::vector<std::vector<int>>& shapes,
                                                  cv::Size input, int num_classes);

/// Width and height of the model's image input, read from the ONNX protobuf (first graph input
/// that is not an initializer, of rank 4 as NCHW). nullopt when that input has symbolic
/// dimensions. Throws InputError naming the file when it is not a parseable ONNX model.
std::optional<cv::Size> onnxInputSize(const std::filesystem::path& file);

}  // namespace canyon::vision
