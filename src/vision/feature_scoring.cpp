#include "vision/feature_scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vision/coco_names.h"

namespace canyon::vision {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(long num, long den) { return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : kNaN; }

}  // namespace

const char* toString(FeatureTruth t) {
  switch (t) {
    case FeatureTruth::kScene: return "scene";
    case FeatureTruth::kMoving: return "moving";
    case FeatureTruth::kParked: return "parked";
    case FeatureTruth::kStaticObject: return "static-object";
    case FeatureTruth::kBorder: return "border";
  }
  return "?";
}

FeatureTruth featureTruth(const cv::Mat& label16, cv::Point2f px, const ObjectTable& objects,
                          const ScoringOptions& options) {
  CV_Assert(label16.type() == CV_16UC1 && !label16.empty());
  const int u = std::clamp(static_cast<int>(std::lround(px.x)), 0, label16.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(px.y)), 0, label16.rows - 1);
  const uint16_t id = label16.at<uint16_t>(v, u);
  const int r = std::max(0, options.border_px);
  for (int y = std::max(0, v - r); y <= std::min(label16.rows - 1, v + r); ++y)
    for (int x = std::max(0, u - r); x <= std::min(label16.cols - 1, u + r); ++x)
      if (label16.at<uint16_t>(y, x) != id) return FeatureTruth::kBorder;
  if (id == 0) return FeatureTruth::kScene;
  const auto it = objects.find(id);
  if (it == objects.end()) return FeatureTruth::kStaticObject;  // unknown id: not a known mover
  if (it->second.moving) return FeatureTruth::kMoving;
  const std::string cls = canonicalClassName(it->second.class_name);
  for (const auto& c : options.vehicle_classes)
    if (canonicalClassName(c) == cls) return FeatureTruth::kParked;
  return FeatureTruth::kStaticObject;
}

void DynamicScore::add(const FrameFeature& f, FeatureTruth t) {
  const FeatureClass c = f.cls();
  if (c == FeatureClass::kNew) return;
  ++observations[static_cast<int>(t)];
  if (t == FeatureTruth::kBorder) return;
  const bool flag = c == FeatureClass::kDynamic;
  const bool moving = t == FeatureTruth::kMoving;
  flagged += flag;
  flagged_moving += flag && moving;
  flagged_scene += flag && t == FeatureTruth::kScene;
  flagged_parked += flag && t == FeatureTruth::kParked;
  flagged_held += flag && !moving && f.held;
  region += f.region != 0;
  region_moving += f.region != 0 && moving;
  if (moving) {
    moving_removed += flag || c == FeatureClass::kOutlier;
    if (!flag) {
      if (f.region == 0) {
        ++miss_outside_region;
      } else if (c == FeatureClass::kUnverified) {
        ++miss_unverified;
      } else {
        ++miss_passed;
        miss_passed_motion_px.push_back(static_cast<float>(f.decision.motion_px));
      }
    }
  }
  if (t == FeatureTruth::kParked) {
    parked_kept += f.usable();
    parked_outside_region += f.region == 0;
    if (!f.usable()) {
      if (f.decision.epipolar_failed && f.decision.epipolar_decides) ++parked_epipolar_failed;
      else if (f.decision.motion_failed) ++parked_motion_failed;
      else ++parked_other;
    }
  }
}

void DynamicScore::merge(const DynamicScore& o) {
  for (int i = 0; i < kFeatureTruthCount; ++i) observations[i] += o.observations[i];
  flagged += o.flagged, flagged_moving += o.flagged_moving;
  flagged_scene += o.flagged_scene, flagged_parked += o.flagged_parked, flagged_held += o.flagged_held;
  region += o.region, region_moving += o.region_moving;
  moving_removed += o.moving_removed;
  parked_kept += o.parked_kept, parked_outside_region += o.parked_outside_region;
  miss_outside_region += o.miss_outside_region, miss_unverified += o.miss_unverified;
  miss_passed += o.miss_passed;
  miss_passed_motion_px.insert(miss_passed_motion_px.end(), o.miss_passed_motion_px.begin(),
                               o.miss_passed_motion_px.end());
  parked_epipolar_failed += o.parked_epipolar_failed, parked_motion_failed += o.parked_motion_failed;
  parked_other += o.parked_other;
}

double DynamicScore::precision() const { return ratio(flagged_moving, flagged); }
double DynamicScore::recall() const { return ratio(flagged_moving, moving()); }
double DynamicScore::parkedKept() const { return ratio(parked_kept, parked()); }
double DynamicScore::detectorPrecision() const { return ratio(region_moving, region); }
double DynamicScore::detectorRecall() const { return ratio(region_moving, moving()); }
double DynamicScore::detectorParkedKept() const { return ratio(parked_outside_region, parked()); }

void scoreFrame(const FrontendFrame& frame, const cv::Mat& label16, const ObjectTable& objects,
                const ScoringOptions& options, DynamicScore& score) {
  for (const FrameFeature& f : frame.features) score.add(f, featureTruth(label16, f.px_left, objects, options));
}

}  // namespace canyon::vision
