#pragma once
// Pieces shared by the detector backends: fitting an image into the network input (stretch or
// letterbox) and mapping boxes back, non-maximum suppression, blob creation, the box mask,
// and model-file checks that turn loader failures into InputError.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "vision/detection.h"

namespace canyon::vision {

/// A box before NMS; coordinates in whatever frame the caller states.
struct Candidate {
  int class_id = -1;
  float score = 0.0f;
  cv::Rect2f box;
};

enum class PadPlacement { kCentre, kTopLeft };

/// Image pixels -> network-input pixels: x_in = x * scale_x + pad_x. Continuous coordinates:
/// pixel i spans [i, i + 1), so the image [0, W) maps onto [pad_x, pad_x + resized.width).
struct InputTransform {
  double scale_x = 1.0;
  double scale_y = 1.0;
  int pad_x = 0;
  int pad_y = 0;
  cv::Size resized;  ///< size of the scaled image inside the input

  cv::Point2d toInput(cv::Point2d p_image) const;
  cv::Point2d toImage(cv::Point2d p_input) const;
  cv::Rect2f boxToImage(const cv::Rect2f& box_input) const;
};

/// Stretch (letterbox false) or keep the aspect ratio and pad (letterbox true).
InputTransform fitTransform(cv::Size image, cv::Size input, bool letterbox, PadPlacement placement);

/// The input-sized image: `image` resized by `t` and padded with `pad_value`.
cv::Mat applyTransform(const cv::Mat& image, const InputTransform& t, cv::Size input,
                       const cv::Scalar& pad_value);

/// Per-channel value = (pixel * scale - mean) / stddev, in the image's (BGR) channel order, then
/// optionally swapped to RGB. Produces an NCHW float blob.
struct BlobSpec {
  double scale = 1.0 / 255.0;
  cv::Scalar mean{0.0, 0.0, 0.0};
  cv::Scalar stddev{1.0, 1.0, 1.0};
  bool swap_rb = true;
};
cv::Mat makeBlob(const cv::Mat& input_bgr, const BlobSpec& spec);

/// A BGR 8-bit view or copy of a grey, BGR or BGRA image. Throws std::invalid_argument if empty
/// or of another type.
cv::Mat toBgr(const cv::Mat& image);

float iou(const cv::Rect2f& a, const cv::Rect2f& b);

/// Greedy NMS within each class: candidates sorted by score (ties: lower index first), one
/// suppresses any later one of its class with IoU > iou_threshold. Returns at most max_keep,
/// highest score first.
std::vector<Candidate> nonMaxSuppression(std::vector<Candidate> candidates, float iou_threshold,
                                         int max_keep);

/// Detections with names and dynamic flags from candidates in image pixels (clipped to the
/// image), and the mask: each dynamic box filled with 1 + its index (capped at 254), larger
/// boxes first so that a small object in front of a large one (a person before a bus) keeps
/// its own label.
DetectionResult makeBoxResult(const std::vector<Candidate>& kept, cv::Size image,
                              const std::vector<std::string>& class_names,
                              const std::vector<bool>& dynamic);

/// Throws InputError naming `file` unless it is a non-empty regular file.
void requireModelFile(const std::filesystem::path& file, const std::string& what);

/// Runs an OpenCV loader; a cv::Exception or an empty net becomes InputError naming `file`.
cv::dnn::Net loadNet(const std::filesystem::path& file, const std::function<cv::dnn::Net()>& loader);

/// Forward pass over all unconnected outputs, in `names` order.
std::vector<cv::Mat> forwardAll(cv::dnn::Net& net, const std::vector<std::string>& names);

/// Shape of `m` with leading dimensions of size 1 removed (at least one dimension kept).
std::vector<int> squeezedShape(const cv::Mat& m);
std::string shapeString(const std::vector<int>& shape);

}  // namespace canyon::vision
