#pragma once
// Options of the dynamic-object detectors (see detector.h). Defaults follow the paper (Li et al.,
// Remote Sensing 2025): the 19 COCO classes that can move are "dynamic"; everything else a
// detector reports is kept in the result but does not mark pixels in the mask.
#include <string>
#include <vector>

namespace canyon::vision {

/// How the image is fitted into the network input.
enum class LetterboxMode {
  /// The model's own preprocessing (models/SOURCES.md: YOLOX, YOLOv5/v8 letterbox; darknet,
  /// FastestDet, NanoDet stretch), except that a stretching model letterboxes an image whose
  /// aspect ratio it would distort by more than DetectorOptions::max_stretch.
  kModelDefault,
  kOff,  ///< always stretch the image to the input size (aspect ratio not kept)
  kOn,   ///< always keep the aspect ratio and pad (grey 114)
};

struct DetectorOptions {
  /// Model file; its extension picks the backend: .cfg darknet (the .weights file beside it),
  /// .onnx (layout recognised from the output shapes), .net ENet Torch7 segmenter.
  std::string model_path;
  /// Class names, one per line, in the model's class order; empty: the built-in COCO-80 list
  /// (darknet order) or, for ENet, the 20 Cityscapes classes.
  std::string class_names_path;
  /// Network input in pixels; 0: the model's own ([net] of the .cfg, the ONNX input shape,
  /// 640x320 for ENet). Fixed-shape ONNX models reject other sizes.
  int input_width = 0;
  int input_height = 0;
  /// Minimum class score in [0, 1] for a box to be reported (objectness x class probability
  /// where the model has an objectness output). Darknet's region layer already zeroes class
  /// probabilities below 0.2, so lower values have no effect there.
  float conf_threshold = 0.25f;
  float nms_iou = 0.45f;    ///< per-class non-maximum suppression IoU threshold, in (0, 1]
  int max_detections = 100; ///< boxes kept per image after NMS (highest scores first)
  LetterboxMode letterbox = LetterboxMode::kModelDefault;
  /// kModelDefault: largest aspect-ratio distortion (a factor, >= 1) a stretching model is
  /// given. The COCO models are trained with some aspect jitter and cope with a 4:3 or 2:1
  /// frame squeezed into their square input, but KITTI's 3.3:1 squeezes cars into shapes they
  /// no longer recognise (NanoDet-m 320 finds none at all).
  float max_stretch = 2.0f;
  /// Box-detector classes whose boxes are painted into the mask (COCO names; darknet spellings
  /// such as "motorbike" are accepted too).
  std::vector<std::string> dynamic_classes = {
      "person", "bicycle", "car",   "motorcycle", "airplane", "bus",   "train",
      "truck",  "boat",    "bird",  "cat",        "dog",      "horse", "sheep",
      "cow",    "elephant", "bear", "zebra",      "giraffe"};
  /// Segmenter (ENet, Cityscapes) classes whose pixels are painted into the mask.
  std::vector<std::string> segmenter_dynamic_classes = {
      "person", "rider", "car", "truck", "bus", "train", "motorcycle", "bicycle"};
  /// Segmenter: a connected region of one dynamic class is reported as a Detection when it
  /// covers at least this fraction of the image (smaller ones still mark the mask).
  float segmenter_min_area = 0.002f;
  /// Segmenter: largest aspect-ratio distortion accepted when stretching the image into the
  /// network input (ENet: 2:1); beyond it the image is covered by overlapping tiles of the
  /// input's shape, one forward pass each (KITTI 1241x376: 2, a 3:4 portrait: 3). <= 1: always
  /// stretch.
  float segmenter_max_stretch = 1.5f;
  /// OpenCV worker threads (cv::setNumThreads, which is process-wide); 0: leave OpenCV's setting.
  int threads = 0;

  /// Throws UsageError naming the first inconsistent field ("detector.<field>").
  void validate() const;
};

}  // namespace canyon::vision
