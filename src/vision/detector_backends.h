#pragma once
// Backend factories behind makeDetector() (detector.cpp picks one by the model's extension) and
// the box-detector base they share. Internal to the vision module.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "vision/detector.h"
#include "vision/detector_common.h"

namespace canyon::vision {

std::unique_ptr<Detector> makeDarknetDetector(const DetectorOptions& options);
std::unique_ptr<Detector> makeOnnxDetector(const DetectorOptions& options);
std::unique_ptr<Detector> makeEnetSegmenter(const DetectorOptions& options);

/// Class names of a box detector: options.class_names_path, else the built-in COCO-80 list.
std::vector<std::string> boxClassNames(const DetectorOptions& options);

/// The path every box detector takes: fit the image into the input, blob, forward (timed),
/// backend-specific decode, boxes back to the image, per-class NMS, result and mask.
class BoxDetector : public Detector {
 public:
  struct Setup {
    std::string name;
    cv::dnn::Net net;
    cv::Size input;
    BlobSpec blob;
    bool letterbox = false;
    /// > 0: letterbox anyway an image that stretching would distort by more than this factor.
    double letterbox_beyond_stretch = 0.0;
    PadPlacement placement = PadPlacement::kCentre;
    std::vector<std::string> class_names;
  };
  BoxDetector(Setup setup, const DetectorOptions& options);

  DetectionResult detect(const cv::Mat& bgr_or_gray) final;
  std::string name() const final { return setup_.name; }

 protected:
  /// Appends candidates in network-input pixels decoded from the forward outputs.
  virtual void decode(const std::vector<cv::Mat>& outputs, float conf, std::vector<Candidate>& out) const = 0;
  const Setup& setup() const { return setup_; }
  int numClasses() const { return static_cast<int>(setup_.class_names.size()); }

 private:
  Setup setup_;
  std::vector<std::string> output_names_;
  std::vector<bool> dynamic_;
  float conf_;
  float nms_iou_;
  int max_detections_;
};

/// Sets s.letterbox and s.letterbox_beyond_stretch from the options for a model whose own
/// preprocessing letterboxes (model_letterboxes) or stretches.
void chooseFit(const DetectorOptions& options, bool model_letterboxes, BoxDetector::Setup& s);

/// Factor by which stretching `image` to `input` changes its aspect ratio (>= 1).
double aspectDistortion(cv::Size image, cv::Size input);

}  // namespace canyon::vision
