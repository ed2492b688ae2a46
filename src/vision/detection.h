#pragma once
// Output of a dynamic-object detector (bounding-box detector or semantic segmenter) on one image.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::vision {

struct Detection {
  int class_id = -1;        ///< COCO-80 index (darknet order, models/coco.names) or segmenter class
  std::string class_name;
  float score = 0.0f;       ///< confidence in [0, 1]
  cv::Rect2f box;           ///< pixels in the input image
  bool dynamic_class = false;  ///< class is in the configured dynamic set (the paper's 19 COCO classes)
};

/// Detections of one frame and the pixel mask of dynamic-class regions.
struct DetectionResult {
  int64_t stamp_ns = 0;
  std::vector<Detection> detections;
  /// CV_8U, image size. 0: no dynamic-class object; k > 0: inside the region of detection k-1
  /// (255 for segmenter pixels without an instance).
  cv::Mat mask;
  double forward_ms = 0.0;  ///< network forward time (summed over the tiles of a tiled segmenter)
  double total_ms = 0.0;    ///< whole detect() call: preprocessing, forward, decoding, NMS, mask
};

}  // namespace canyon::vision
