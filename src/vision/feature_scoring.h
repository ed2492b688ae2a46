#pragma once
// Scores the front-end's dynamic-feature decisions against a simulated dataset's ground truth
// (labels/cam0/<stamp>.png + labels/object_list.csv, see oracle_detector.h).
//
// Truth of a feature = the object id under its (distorted) left pixel, rounded:
//   kMoving        an object labelled moving;
//   kParked        a static object of a vehicle class (a parked car, bus, truck, bicycle);
//   kStaticObject  another static object (none in the built-in scenarios);
//   kScene         id 0: the static scene or the sky;
//   kBorder        with border_px > 0: a different id within border_px of the pixel -- a
//                  corner on an object's outline belongs to both sides, so it is left out.
// Scored observations: every feature of a frame except first observations (kNew). "Flagged"
// is FeatureClass::kDynamic (held ones included), "kept" is usable() (kStatic or
// kCandidateKept). Precision = flagged on movers / flagged; recall = flagged on movers /
// observations on movers; parked kept = kept / observations on parked vehicles.
// The detector alone (every feature inside a region rejected, no validation) is scored on the
// same observations by their region label, which shows what the validation adds.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/frontend.h"
#include "vision/oracle_detector.h"

namespace canyon::vision {

enum class FeatureTruth : uint8_t { kScene, kMoving, kParked, kStaticObject, kBorder };
inline constexpr int kFeatureTruthCount = 5;
const char* toString(FeatureTruth t);

struct ScoringOptions {
  int border_px = 0;
  std::vector<std::string> vehicle_classes = {"car", "bus", "truck", "bicycle", "motorcycle"};
};

FeatureTruth featureTruth(const cv::Mat& label16, cv::Point2f px, const ObjectTable& objects,
                          const ScoringOptions& options = {});

struct DynamicScore {
  std::array<long, kFeatureTruthCount> observations{};  ///< scored observations by truth
  long flagged = 0, flagged_moving = 0;                 ///< kDynamic (border excluded)
  long flagged_scene = 0, flagged_parked = 0;           ///< false flags by truth
  long flagged_held = 0;                                ///< false flags kept by dynamic_hold_frames
  long region = 0, region_moving = 0;                   ///< inside a mask region (border excluded)
  long moving_removed = 0;                              ///< movers flagged or outliers
  long parked_kept = 0, parked_outside_region = 0;
  // Why movers were not flagged:
  long miss_outside_region = 0;  ///< no region under them (mask propagation / detector miss)
  long miss_unverified = 0;      ///< no camera-motion model that frame
  long miss_passed = 0;          ///< in a region, passed both tests (slow, or along the epipolar line)
  std::vector<float> miss_passed_motion_px;  ///< their motion residual (NaN: not tested)
  // Why parked-vehicle features were not kept:
  long parked_epipolar_failed = 0, parked_motion_failed = 0, parked_other = 0;

  void add(const FrameFeature& f, FeatureTruth t);
  void merge(const DynamicScore& o);
  long moving() const { return observations[static_cast<int>(FeatureTruth::kMoving)]; }
  long parked() const { return observations[static_cast<int>(FeatureTruth::kParked)]; }
  double precision() const;          ///< NaN when nothing was flagged
  double recall() const;             ///< NaN without movers
  double parkedKept() const;         ///< NaN without parked-vehicle observations
  double detectorPrecision() const;  ///< detector alone
  double detectorRecall() const;
  double detectorParkedKept() const;
};

/// Adds every feature of the frame (label16: that frame's cam0 label image).
void scoreFrame(const FrontendFrame& frame, const cv::Mat& label16, const ObjectTable& objects,
                const ScoringOptions& options, DynamicScore& score);

}  // namespace canyon::vision
