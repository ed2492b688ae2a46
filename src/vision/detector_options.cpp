#include "vision/detector_options.h"

#include "common/diagnostics.h"

namespace canyon::vision {

void DetectorOptions::validate() const {
  if (model_path.empty()) throw UsageError("detector.model_path is empty");
  if (input_width < 0 || input_height < 0 || (input_width == 0) != (input_height == 0))
    throw UsageError("detector.input_width/input_height: both 0 (model's own) or both positive");
  if (!(conf_threshold >= 0.0f && conf_threshold <= 1.0f))
    throw UsageError("detector.conf_threshold must be in [0, 1]");
  if (!(nms_iou > 0.0f && nms_iou <= 1.0f)) throw UsageError("detector.nms_iou must be in (0, 1]");
  if (!(max_stretch >= 1.0f)) throw UsageError("detector.max_stretch must be at least 1");
  if (max_detections < 1) throw UsageError("detector.max_detections must be at least 1");
  if (!(segmenter_min_area >= 0.0f && segmenter_min_area < 1.0f))
    throw UsageError("detector.segmenter_min_area must be in [0, 1)");
  if (threads < 0) throw UsageError("detector.threads must not be negative");
}

}  // namespace canyon::vision
