#pragma once
// The vision front-end stage: one stereo frame in, the frame's tracked features out.
//
// Per frame, in this order (each step is its own class, see the headers):
//  1. FeatureTracker::trackExisting  KLT from the previous left image (gyro-predicted start
//                                    when R_c1_c0 is given), forward-backward check;
//  2. FeatureTracker::replenish      new corners in thin grid cells;
//  3. KeyframeSelector               parallax / track count / time;
//  4. the dynamic-object mask        the caller's mask for this frame if given; else, on a
//                                    keyframe, the MaskProvider's (the detector, run
//                                    synchronously in sequential mode); else the last mask
//                                    carried on by MaskPropagator, whose labels only tracks
//                                    born since the last fresh mask take: older tracks keep
//                                    the label they had on it (labels_by_track);
//  5. StereoMatcher                  left->right KLT, rectified-epipolar check, depth;
//  6. DynamicFilter                  mask candidates + epipolar + motion consistency, using
//                                    last frame's stereo points for the metric motion test;
//                                    then the same tests over the track's last
//                                    baseline_frames frames (dynamic_filter.h, step 4), the
//                                    camera motion over them the chain of the two-frame
//                                    motions (baseline_chain), limits from the static set's
//                                    residual spread; a track's baseline starts after its
//                                    last failed step (baseline_rebase);
//  7. bookkeeping                    outliers stop being tracked (drop_outliers); dynamic
//                                    features are kept tracked but flagged, so their motion
//                                    steers the mask and the flags stay visible; a track
//                                    confirmed twice is held dynamic (dynamic_hold_*); a
//                                    candidate of a mostly flagged region is flagged at half
//                                    its limit (region_support_*, applyRegionSupport).
// The tracker's own RANSAC is off here: the dynamic filter is the geometric check, because
// a RANSAC over all features would silently remove the moving ones before they are judged.
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/calibration.h"
#include "vision/camera_model.h"
#include "vision/dynamic_filter.h"
#include "vision/feature_tracker.h"
#include "vision/image_source.h"
#include "vision/keyframe_selector.h"
#include "vision/mask_propagation.h"
#include "vision/stereo_matcher.h"

namespace canyon::vision {

struct FrontendOptions {
  TrackerOptions tracker = [] {
    TrackerOptions o;
    o.ransac = false;  // the dynamic filter does the geometric check
    return o;
  }();
  StereoOptions stereo;
  KeyframeOptions keyframe;
  DynamicFilterOptions filter;
  MaskPropagationOptions propagation;
  bool drop_outliers = true;   ///< stop tracking features rejected as outliers
  bool drop_dynamic = false;   ///< stop tracking confirmed-dynamic features
  bool detect_in_regions = true;  ///< start new features inside dynamic regions too
  int mask_margin_px = 0;         ///< grow a fresh mask's regions by this much (detector boxes
                                  ///< cut off limbs; segmenters miss object borders), px
  int dynamic_hold_frames = 10;   ///< a confirmed-dynamic track stays dynamic this many
                                  ///< frames while still inside a region (a walker's planted
                                  ///< foot, a car pausing), frames
  int dynamic_hold_min_run = 2;   ///< the hold needs this many two-frame flags within one
                                  ///< hold episode, or one long-baseline flag (1: any flag
                                  ///< starts it; the held false flags on parked cars were
                                  ///< mostly single slips)
  double region_support_ratio = 0.5;   ///< a candidate in a region where >= region_support_
                                       ///< fraction of the >= region_support_min_peers other
                                       ///< features are flagged is flagged at this share of its
                                       ///< limit (0: off)
  double region_support_fraction = 2.0 / 3.0;
  int region_support_min_peers = 3;
  bool baseline_rebase = true;    ///< the long baseline starts no earlier than the track's
                                  ///< last step that failed a two-frame test
  int baseline_frames = 10;       ///< long-baseline test over up to this many frames (a track
                                  ///< of age a in [2, baseline_frames] uses its observation a
                                  ///< frames back); < 2: two-frame tests only
  bool baseline_chain = true;     ///< the long-baseline camera motion is the chain of the
                                  ///< two-frame PnP motions (where each frame has one), not a
                                  ///< PnP over the baseline: the static points that survive
                                  ///< 10 frames are the far ones, whose PnP trades translation
                                  ///< for rotation (docs/vision.md)
  double baseline_noise_sigmas = 3.0;  ///< its limits: at least this many robust sigmas of
                                       ///< the static set's residuals on that baseline
  bool labels_by_track = true;    ///< between masks, a track seen on the last fresh mask keeps
                                  ///< the label it had there (its own measured motion carries
                                  ///< it); only tracks born since read the propagated mask
};

enum class MaskSource : uint8_t { kNone, kGiven, kProvider, kPropagated };

/// One feature of a processed frame.
struct FrameFeature {
  uint64_t id = 0;
  int track_length = 1;
  cv::Point2f px_left;                                  ///< distorted pixel
  Eigen::Vector2d xn_left = Eigen::Vector2d::Zero();    ///< undistorted normalised
  cv::Point2f flow_px;                                  ///< px_left minus last frame's pixel
  bool has_right = false;
  cv::Point2f px_right;
  Eigen::Vector2d xn_right = Eigen::Vector2d::Zero();
  double depth_m = std::numeric_limits<double>::quiet_NaN();  ///< z in the left camera, m
  double depth_sigma_m = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d p_c = Eigen::Vector3d::Zero();        ///< stereo point, left camera frame, m
  uint8_t region = 0;                                   ///< mask label (0: outside)
  bool held = false;                                    ///< dynamic by dynamic_hold_frames
  bool region_supported = false;                        ///< dynamic by region support
  FeatureDecision decision;                             ///< class, residuals, reason
  FeatureClass cls() const { return decision.cls; }
  bool usable() const { return vision::usable(decision.cls); }
};

/// The camera motion a long-baseline test used (evaluation: compare it with the truth).
struct BaselineMotion {
  int frames = 0;                   ///< baseline in frames
  MotionModel model = MotionModel::kNone;
  bool pnp_ok = false;              ///< T_c1_c0 is metric
  bool chained = false;             ///< T_c1_c0 is the chain of two-frame motions
  Eigen::Isometry3d T_c1_c0 = Eigen::Isometry3d::Identity();  ///< current camera <- a frames back
  int static_count = 0;
};

struct FrontendTiming {
  double track_ms = 0, stereo_ms = 0, filter_ms = 0, mask_ms = 0, total_ms = 0;
};

struct FrontendFrame {
  int64_t stamp_ns = 0;
  std::size_t index = 0;
  KeyframeDecision keyframe;
  MaskSource mask_source = MaskSource::kNone;
  cv::Mat mask;                    ///< the mask used (empty if none)
  MotionModel model = MotionModel::kNone;
  bool pnp_ok = false;
  Eigen::Isometry3d T_c1_c0 = Eigen::Isometry3d::Identity();  ///< PnP motion, when pnp_ok
  TrackerStats tracker;
  int stereo_matches = 0;
  std::vector<FrameFeature> features;
  std::vector<BaselineMotion> baselines;  ///< the long-baseline tests run this frame
  FrontendTiming timing;
  int count(FeatureClass c) const;
};

/// Region support (step 7 of process): a candidate-kept feature in a region where at least
/// region_support_fraction of its >= region_support_min_peers fellow features are flagged
/// dynamic, and whose largest test residual reaches region_support_ratio of its limit, is
/// flagged too (region_supported). The object is moving; a far car moving along the line of
/// sight leaves most of its features just under the limits. Returns the indices flagged.
std::vector<std::size_t> applyRegionSupport(std::vector<FrameFeature>& features, const FrontendOptions& options);

/// Called on keyframes without a caller-given mask: returns the detector's mask for the frame.
using MaskProvider = std::function<std::optional<cv::Mat>(const StereoFrame&)>;

class Frontend {
 public:
  /// right: the right camera (nullopt for mono); T_c0_c1: right camera to left camera.
  Frontend(CameraModel left, std::optional<CameraModel> right,
           const Eigen::Isometry3d& T_c0_c1 = Eigen::Isometry3d::Identity(), FrontendOptions options = {});
  /// cameras[0] left, cameras[1] right (if present) of a calib.yaml.
  static Frontend fromCalibration(const Calibration& calib, FrontendOptions options = {});
  /// The same from a dataset's calib.yaml (config/calibration_yaml.h; InputError naming the file).
  static Frontend fromCalibrationFile(const std::string& calib_yaml, FrontendOptions options = {});

  void setMaskProvider(MaskProvider provider) { provider_ = std::move(provider); }

  /// mask: CV_8U of the image size for THIS frame (DetectionResult::mask), or empty.
  /// R_c1_c0: gyro rotation from the previous frame's camera to this one, or nullopt.
  FrontendFrame process(const StereoFrame& frame, const cv::Mat& mask = {},
                        const std::optional<Eigen::Matrix3d>& R_c1_c0 = std::nullopt);
  void reset();

  const FeatureTracker& tracker() const { return tracker_; }
  const FrontendOptions& options() const { return options_; }

 private:
  struct PrevObs {
    cv::Point2f px_right;
    bool has_right = false;
    Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
    double depth_sigma_m = 0.0;
    bool has_point = false;
  };

  CameraModel left_;
  std::optional<StereoMatcher> stereo_;
  FrontendOptions options_;
  FeatureTracker tracker_;
  KeyframeSelector keyframes_;
  DynamicFilter filter_;
  MaskPropagator propagator_;
  MaskProvider provider_;
  struct HistObs {
    Eigen::Vector2d xn = Eigen::Vector2d::Zero();
    Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
    double depth_sigma_m = 0.0;
    bool has_point = false;
  };
  /// Runs the long-baseline tests and records them in out.features[i].decision.
  /// link: this frame's two-frame metric motion (nullopt: none), the last link of the chain.
  void testBaseline(const std::vector<FilterFeature>& in, std::vector<FeatureDecision>& decisions,
                    std::vector<BaselineMotion>& motions, const std::optional<Eigen::Isometry3d>& link) const;

  DynamicFilter far_filter_;                       ///< the filter with noise_sigmas for step 4
  std::deque<std::unordered_map<uint64_t, HistObs>> history_;  ///< back(): the previous frame
  /// Beside history_: the two-frame metric motion into that frame from the one before it.
  std::deque<std::optional<Eigen::Isometry3d>> links_;
  std::unordered_map<uint64_t, PrevObs> prev_;
  struct HoldState {
    int age = 0;  ///< frames since last confirmed dynamic
    int run = 0;  ///< confirmations since the track last left the hold
  };
  std::unordered_map<uint64_t, HoldState> dynamic_age_;
  std::unordered_map<uint64_t, int> since_jump_;   ///< frames since the track's last failed step
  std::unordered_set<uint64_t> moving_;             ///< ids whose last test found motion
  std::unordered_map<uint64_t, uint8_t> track_label_;  ///< label of each track on the last fresh mask
  cv::Mat last_mask_;
  std::optional<Eigen::Matrix3d> R_ck_kf_;          ///< gyro rotation since the keyframe
};

const char* toString(MaskSource s);

}  // namespace canyon::vision
