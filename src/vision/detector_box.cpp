#include <algorithm>
#include <chrono>
#include <utility>

#include "vision/coco_names.h"
#include "vision/detector_backends.h"

namespace canyon::vision {

std::vector<std::string> boxClassNames(const DetectorOptions& options) {
  if (options.class_names_path.empty()) return cocoClassNames();
  return readClassNames(options.class_names_path);
}

void chooseFit(const DetectorOptions& options, bool model_letterboxes, BoxDetector::Setup& s) {
  s.letterbox_beyond_stretch = 0.0;
  switch (options.letterbox) {
    case LetterboxMode::kOn: s.letterbox = true; return;
    case LetterboxMode::kOff: s.letterbox = false; return;
    case LetterboxMode::kModelDefault: break;
  }
  s.letterbox = model_letterboxes;
  if (!model_letterboxes) s.letterbox_beyond_stretch = options.max_stretch;
}

double aspectDistortion(cv::Size image, cv::Size input) {
  const double a = static_cast<double>(image.width) / image.height;
  const double b = static_cast<double>(input.width) / input.height;
  return std::max(a / b, b / a);
}

BoxDetector::BoxDetector(Setup setup, const DetectorOptions& options)
    : setup_(std::move(setup)),
      output_names_(setup_.net.getUnconnectedOutLayersNames()),
      dynamic_(classFlags(setup_.class_names, options.dynamic_classes, "detector.dynamic_classes")),
      conf_(options.conf_threshold),
      nms_iou_(options.nms_iou),
      max_detections_(options.max_detections) {}

DetectionResult BoxDetector::detect(const cv::Mat& bgr_or_gray) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const cv::Mat bgr = toBgr(bgr_or_gray);
  const bool letterbox = setup_.letterbox || (setup_.letterbox_beyond_stretch > 0.0 &&
                                               aspectDistortion(bgr.size(), setup_.input) > setup_.letterbox_beyond_stretch);
  const InputTransform t = fitTransform(bgr.size(), setup_.input, letterbox, setup_.placement);
  // 114 is the grey the YOLO family pads with in training; stretched inputs have no padding.
  const cv::Mat input = applyTransform(bgr, t, setup_.input, cv::Scalar(114, 114, 114));
  setup_.net.setInput(makeBlob(input, setup_.blob));

  const auto f0 = Clock::now();
  const std::vector<cv::Mat> outputs = forwardAll(setup_.net, output_names_);
  const auto f1 = Clock::now();

  std::vector<Candidate> candidates;
  decode(outputs, conf_, candidates);
  for (Candidate& c : candidates) c.box = t.boxToImage(c.box);
  DetectionResult r = makeBoxResult(nonMaxSuppression(std::move(candidates), nms_iou_, max_detections_),
                                    bgr.size(), setup_.class_names, dynamic_);
  r.forward_ms = std::chrono::duration<double, std::milli>(f1 - f0).count();
  r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return r;
}

}  // namespace canyon::vision
