#pragma once
// The "oracle" detector: a simulated dataset's ground-truth labels in the place of a DNN
// (`--detector oracle`, docs/cli.md). The simulator (src/sim/dataset_writer.h) writes
//   DIR/labels/object_list.csv   #object_id,class,coco_id,moving,length_m,width_m,height_m
//   DIR/labels/cam0/<stamp>.png  16-bit object id per pixel, 0: static scene or sky
// and the oracle turns the label image of a frame into the DetectionResult a perfect detector
// would give: one Detection per visible object of a dynamic class (box of its visible pixels,
// score 1) and the mask labelled as the DNN backends label it (1 + index, capped at 254).
// By default it reports every object of a dynamic class WHETHER OR NOT IT MOVES, like a real
// detector, so that the dual validation has to tell a parked car from a moving one;
// `moving_only` makes it a motion oracle instead (an upper bound on what a mask can give).
// `shape = kBoxes` paints the boxes instead of the pixels (what a box detector's mask covers:
// the object and the background around it), larger boxes first as the DNN backends do.
//
// The frame is found by its stamp, so the oracle implements Detector::detectAt (which the
// DetectorWorker and the front-end's mask provider call); detect(image) alone throws.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"
#include "vision/detector_options.h"

namespace canyon::vision {

/// One row of labels/object_list.csv.
struct LabelledObject {
  uint32_t id = 0;
  std::string class_name;  ///< COCO name: car, bus, truck, bicycle, person
  int coco_id = -1;
  bool moving = false;
};
using ObjectTable = std::unordered_map<uint32_t, LabelledObject>;

/// Reads DIR/labels/object_list.csv. Throws InputError naming the file (and line) when it is
/// missing or a row does not parse.
ObjectTable readObjectList(const std::filesystem::path& dataset_dir);

/// DIR/labels/camN/<stamp>.png as CV_16U. Throws InputError naming the file when it is missing
/// or not a 16-bit single-channel image.
cv::Mat readLabelImage(const std::filesystem::path& dataset_dir, int64_t stamp_ns, int camera = 0);

enum class OracleShape : uint8_t { kPixels, kBoxes };

struct OracleOptions {
  std::vector<std::string> dynamic_classes = DetectorOptions{}.dynamic_classes;
  bool moving_only = false;   ///< report only objects labelled moving
  OracleShape shape = OracleShape::kPixels;
  int min_pixels = 1;         ///< objects with fewer visible pixels are not reported
  int camera = 0;             ///< label folder camN
};

/// The detections of one label image (pure; no file access).
DetectionResult oracleDetections(const cv::Mat& label16, const ObjectTable& objects, const OracleOptions& options);

class OracleDetector final : public Detector {
 public:
  /// Reads the object list now; label images are read per frame.
  OracleDetector(std::filesystem::path dataset_dir, OracleOptions options = {});
  DetectionResult detectAt(int64_t stamp_ns, const cv::Mat& image) override;
  /// Throws std::logic_error: the oracle needs the frame's stamp.
  DetectionResult detect(const cv::Mat& image) override;
  std::string name() const override { return options_.moving_only ? "oracle:moving" : "oracle"; }
  const ObjectTable& objects() const { return objects_; }

 private:
  std::filesystem::path dir_;
  OracleOptions options_;
  ObjectTable objects_;
};

}  // namespace canyon::vision
