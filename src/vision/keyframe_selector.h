#pragma once
// Keyframe choice for the front-end: a frame becomes a keyframe when the features seen at the
// last keyframe have moved enough (mean parallax, rotation-compensated when the gyro's rotation
// since the keyframe is given, since rotation alone gives no depth), when too few of them are
// still tracked, or when too much time has passed; never sooner than min_interval_s.
// Keyframes are where the detector runs and the estimator adds a state.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "vision/feature_tracker.h"

namespace canyon::vision {

struct KeyframeOptions {
  double min_parallax_px = 10.0;   ///< mean parallax w.r.t. the last keyframe, px
  int min_tracked = 50;            ///< fewer keyframe features still tracked -> keyframe
  double min_tracked_ratio = 0.5;  ///< share of the keyframe's features still tracked
  double max_interval_s = 0.5;     ///< a keyframe at least this often, s
  double min_interval_s = 0.0;     ///< never sooner, s
};

enum class KeyframeReason : uint8_t { kNone, kFirst, kParallax, kTrackCount, kTrackRatio, kTime };

struct KeyframeDecision {
  bool keyframe = false;
  KeyframeReason reason = KeyframeReason::kNone;
  double parallax_px = 0.0;  ///< mean over the keyframe's features still tracked
  int tracked = 0;           ///< of the keyframe's features, still tracked
};

class KeyframeSelector {
 public:
  explicit KeyframeSelector(KeyframeOptions options = {}) : options_(options) {}

  /// focal_px converts normalised parallax to pixels. R_ck_kf (optional) rotates the last
  /// keyframe's camera frame into the current one. A keyframe is remembered at once.
  KeyframeDecision update(int64_t stamp_ns, const std::vector<Track>& tracks, double focal_px,
                          const std::optional<Eigen::Matrix3d>& R_ck_kf = std::nullopt);
  void reset() { kf_xn_.clear(), have_kf_ = false; }

 private:
  void remember(int64_t stamp_ns, const std::vector<Track>& tracks);

  KeyframeOptions options_;
  std::unordered_map<uint64_t, Eigen::Vector2d> kf_xn_;
  int64_t kf_stamp_ns_ = 0;
  bool have_kf_ = false;
};

const char* toString(KeyframeReason r);

}  // namespace canyon::vision
