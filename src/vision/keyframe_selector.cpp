#include "vision/keyframe_selector.h"

namespace canyon::vision {

const char* toString(KeyframeReason r) {
  switch (r) {
    case KeyframeReason::kNone: return "none";
    case KeyframeReason::kFirst: return "first";
    case KeyframeReason::kParallax: return "parallax";
    case KeyframeReason::kTrackCount: return "track-count";
    case KeyframeReason::kTrackRatio: return "track-ratio";
    case KeyframeReason::kTime: return "time";
  }
  return "?";
}

void KeyframeSelector::remember(int64_t stamp_ns, const std::vector<Track>& tracks) {
  kf_xn_.clear();
  for (const Track& t : tracks) kf_xn_.emplace(t.id, t.xn);
  kf_stamp_ns_ = stamp_ns;
  have_kf_ = true;
}

KeyframeDecision KeyframeSelector::update(int64_t stamp_ns, const std::vector<Track>& tracks, double focal_px,
                                          const std::optional<Eigen::Matrix3d>& R_ck_kf) {
  KeyframeDecision d;
  if (!have_kf_) {
    d.keyframe = true;
    d.reason = KeyframeReason::kFirst;
    d.tracked = static_cast<int>(tracks.size());
    remember(stamp_ns, tracks);
    return d;
  }
  double sum = 0.0;
  for (const Track& t : tracks) {
    const auto it = kf_xn_.find(t.id);
    if (it == kf_xn_.end()) continue;
    Eigen::Vector2d ref = it->second;
    if (R_ck_kf) {
      const Eigen::Vector3d b = *R_ck_kf * ref.homogeneous();
      if (b.z() > 1e-6) ref = b.head<2>() / b.z();
    }
    sum += (t.xn - ref).norm();
    ++d.tracked;
  }
  d.parallax_px = d.tracked ? focal_px * sum / d.tracked : 0.0;
  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - kf_stamp_ns_);
  if (dt_s < options_.min_interval_s) return d;
  if (d.parallax_px >= options_.min_parallax_px) d.reason = KeyframeReason::kParallax;
  else if (d.tracked < options_.min_tracked) d.reason = KeyframeReason::kTrackCount;
  else if (static_cast<double>(d.tracked) < options_.min_tracked_ratio * static_cast<double>(kf_xn_.size()))
    d.reason = KeyframeReason::kTrackRatio;
  else if (dt_s >= options_.max_interval_s) d.reason = KeyframeReason::kTime;
  d.keyframe = d.reason != KeyframeReason::kNone;
  if (d.keyframe) remember(stamp_ns, tracks);
  return d;
}

}  // namespace canyon::vision
