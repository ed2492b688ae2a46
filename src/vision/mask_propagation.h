#pragma once
// Carries a detector mask from the frame it was computed on (a keyframe) to later frames,
// so that the detector need only run on keyframes (docs/ARCHITECTURE.md, data flow).
//
// Each region (one mask label) moves with the features that were inside it on the mask's
// frame (its anchors), fitted from the anchor positions then to their positions now, straight
// from the mask frame (no chaining, so errors do not accumulate frame by frame):
//   >= 3 anchors: a similarity (rotation, uniform scale, shift) by RANSAC, the 2-D motion of
//                 a roughly fronto-parallel object; refused if the scale leaves [0.7, 1.4];
//   1-2 anchors or a refused fit: the median shift;
//   none:         the region stays where it was.
// A detector box also covers background, whose features stay still while the object moves;
// so where some anchors of a region are known to move (ids passed as moving, e.g. confirmed
// dynamic by the filter) only those are used. A region without moving anchors (a parked car)
// moves with all of its anchors, i.e. with the scene.
#include <cstdint>
#include <unordered_set>
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::vision {

struct MaskAnchor {
  uint64_t id = 0;
  cv::Point2f px;
};

enum class RegionFit : uint8_t { kStill, kShift, kSimilarity };

struct RegionMotion {
  uint8_t label = 0;
  RegionFit fit = RegionFit::kStill;
  int anchors = 0;  ///< anchors used for the fit
  cv::Matx23d A = cv::Matx23d(1, 0, 0, 0, 1, 0);  ///< mask-frame pixel -> current pixel
};

struct MaskPropagationOptions {
  double ransac_threshold_px = 2.0;
  double min_scale = 0.7, max_scale = 1.4;
  int dilate_px = 2;  ///< grow propagated regions by this much, px, for the fit's error
};

class MaskPropagator {
 public:
  explicit MaskPropagator(MaskPropagationOptions options = {}) : options_(options) {}

  /// A fresh mask (CV_8U, labels as in DetectionResult::mask) on the frame with these features.
  void reset(const cv::Mat& mask, const std::vector<MaskAnchor>& features);
  /// The mask moved to a later frame with these features (by id). moving: ids known to move.
  cv::Mat propagate(const std::vector<MaskAnchor>& current, const std::unordered_set<uint64_t>& moving = {});

  bool empty() const { return size_.empty(); }
  const std::vector<RegionMotion>& motions() const { return motions_; }

 private:
  struct Region {
    uint8_t label = 0;
    cv::Rect box;      ///< bounding box in the mask frame
    cv::Mat pixels;    ///< CV_8U 0/255 over box
    std::vector<MaskAnchor> anchors;
  };
  RegionMotion fit(const Region& r, const std::vector<MaskAnchor>& current,
                   const std::unordered_set<uint64_t>& moving) const;

  MaskPropagationOptions options_;
  cv::Size size_;
  std::vector<Region> regions_;
  std::vector<RegionMotion> motions_;
};

}  // namespace canyon::vision
