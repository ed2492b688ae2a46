#pragma once
// Dynamic-object detectors over OpenCV DNN. One interface, several backend families:
//   .cfg   darknet YOLO (Yolo-Fastest 1.1 / 1.1-xl), weights in the .weights file beside it;
//   .onnx  layout recognised from the output shapes: YOLOv5 (1,N,85), YOLOv8 (1,84,N),
//          YOLOX (1,3549,85 raw, grid decode), FastestDet (1024,85) or (1,85,22,22),
//          NanoDet (6 outputs: class scores and distance bins per stride, paired by shape);
//   .net   ENet Torch7 semantic segmenter (Cityscapes): a pixel mask instead of boxes.
// Pre/post-processing of each model follows models/SOURCES.md.
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "vision/detection.h"
#include "vision/detector_options.h"

namespace canyon::vision {

class Detector {
 public:
  virtual ~Detector() = default;
  /// Detects objects in a BGR, BGRA or single-channel grey image (grey is replicated to three
  /// channels). Boxes are in pixels of this image; the mask has its size. Not thread-safe: one
  /// caller at a time (the DetectorWorker owns one per thread).
  virtual DetectionResult detect(const cv::Mat& bgr_or_gray) = 0;
  /// detect() on the frame with this stamp, result stamped; what the DetectorWorker calls.
  /// Detectors that need the frame's identity (the ground-truth oracle, oracle_detector.h)
  /// override it.
  virtual DetectionResult detectAt(int64_t stamp_ns, const cv::Mat& bgr_or_gray) {
    DetectionResult r = detect(bgr_or_gray);
    r.stamp_ns = stamp_ns;
    return r;
  }
  /// Backend and model, e.g. "darknet:yolo-fastest-1.1" or "onnx-yolox:yolox_nano_416".
  virtual std::string name() const = 0;
};

/// Loads the model named by `options.model_path` and returns its backend. Throws UsageError for
/// invalid options or an unknown extension, InputError naming the file for a missing, empty or
/// unreadable model (or an ONNX model whose outputs match no known layout).
std::unique_ptr<Detector> makeDetector(const DetectorOptions& options);

}  // namespace canyon::vision
