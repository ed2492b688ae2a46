#pragma once
// Dynamic-feature rejection by semantic mask and dual geometric validation, after Li et al.,
// Remote Sensing 2025, 17(8), 1371 (YOLO mask + epipolar distance + motion consistency).
//
// Input: the features of one frame with their previous position (undistorted, left camera),
// the label of the dynamic-object mask under them and, where stereo gave one, their 3-D point
// in the previous camera frame. A feature with a nonzero label is a CANDIDATE (it lies on a
// dynamic-class object, which may or may not move: a parked car should keep its features).
//
// 1. Static set S: features with a previous position and label 0. Every camera-motion model
//    below is estimated from S only, so moving objects cannot bias it.
// 2. Model choice (degeneracy of F). With x0, x1 the undistorted pixels of a feature in the
//    previous and current frame:
//    a. kZeroFlow: median_S |x1 - x0| < zero_flow_px: the camera is still. F is undefined
//       (every skew-symmetric F satisfies x^T F x = 0), so motion consistency becomes the
//       flow-magnitude test r = |x1 - x0|, and there is no epipolar test.
//    b. kHomography: a RANSAC homography H fits S to within degenerate_parallax_px at the
//       degenerate_quantile of residuals: the camera rotated without measurable translation
//       (x1 ~ K R K^-1 x0 for all depths) and F is again undetermined. r = |x1 - H x0|; but
//       where PnP on the static stereo points gives the metric motion, features with a stereo
//       point take the reprojection test of 2c instead: H fits when most static features are
//       far, while a slow translation still gives NEAR static objects parallax that H reads as
//       motion (parked cars at the kerb lost 184 of 225 features to it, docs/vision.md).
//    c. kEpipolar: otherwise the epipolar geometry is estimated by RANSAC on S and both tests
//       run. The camera is calibrated, so F is taken in its calibrated form F = K^-T E K^-1,
//       E from 5-point RANSAC with local optimisation (5 DOF instead of F's 7: a free F bends
//       to the noise of the image part it is fitted on and misjudges the rest, e.g. a parked
//       car beside the road), and where PnP below gives the metric motion, E = [t]x R from it:
//       - epipolar distance  d = |x1^T F x0| / sqrt((F x0)_1^2 + (F x0)_2^2)   (px, image 1);
//         a static point lies on its epipolar line, so d > epipolar_threshold_px means motion
//         across the line. Blind to motion ALONG the line (e.g. a car ahead in the same lane),
//         which is what the second test is for:
//       - motion consistency by reprojection: the metric camera motion (R, t) = T_c1_c0 comes
//         from PnP-RANSAC on the static F-inliers with stereo points P0 (previous frame) and
//         their current observations. A static candidate must reappear at
//         x1_hat = pi(R P0 + t); r = f |x1 - x1_hat| (px). The allowance grows with the stereo
//         depth noise, which moves x1_hat along the epipolar line only: with
//         delta = |x1_hat(Z0 + sigma_Z) - x1_hat(Z0)| and tau = reprojection_threshold_px, r
//         must lie inside the ellipse of semi-axes tau + 2 delta along that direction and
//         max(tau, the epipolar limit) across it (reprojection_anisotropic; the recorded limit
//         is the ellipse's radius in the direction of r). With the current stereo point P1 as
//         well, the same test runs backwards (R^T (P1 - t) against x0) and the feature fails
//         only if both directions do (reprojection_both_ways): the two stereo points are
//         independent, so one wrong disparity fails one direction, a mover both. Where this
//         test ran it decides alone (reprojection_decides): the epipolar distance is the
//         across-line part of the same hypothesis, and near static points (large parallax)
//         have across-line errors that its parallax-blind limit does not model.
//       - without a stereo point (or no PnP), the F-consistent cheirality test: decompose
//         E into (R, t) (or take the PnP motion) and triangulate Z1 x1 = Z0 R x0 + t; a static
//         point has Z0 > 0 and Z1 > 0. Decided only where the parallax angle between x1 and
//         R x0 exceeds min_cheirality_parallax_px / f; otherwise the test abstains.
// 3. Decision. A candidate failing either test is kDynamic; passing both, kCandidateKept. A
//    feature outside every region failing either test, at thresholds outlier_threshold_scale
//    times looser (its prior is static), is kOutlier (a bad track or an undetected mover).
//    Features without a previous position are kNew; with fewer than min_static static features
//    no model is built and everything with a previous position is kUnverified.
// Every decision keeps the residuals and the test that failed, for evaluation.
//
// 4. Long baseline (the front-end's track test). Between two frames at 10 Hz a distant walker,
//    a car ahead driving our way or far crossing traffic moves 0.6-1.0 px: below the limits
//    above, which must sit well above the tracking noise. The same tests over n frames (each
//    feature's observation n frames back as "previous", the camera motion over those n frames
//    again from S alone, the stereo point of that frame) see n times the object's motion,
//    while the tracking noise of a KLT track grows only like sqrt(n) (a random walk of
//    per-frame errors) and the depth-noise allowance grows with the translation by itself.
//    The front-end therefore grows the fixed limits by sqrt(n) over n frames (vtest.avi's
//    static camera: without it, background corners dragged by passing people over 5 frames
//    cost 0.03 of precision), and the limits also come from the data, not from a per-dataset
//    setting: with
//    noise_sigmas = k > 0, each limit is max(the fixed limit, k sigma), sigma the robust spread
//    of the same residual over S on this baseline (epipolar: 1.4826 median |d|, a 1-D normal,
//    and, per feature, k sigma_a p with p = |x1 - pi(R x0)| the parallax (the flow after the
//    rotation; the flow itself in the zero-flow / homography models) and sigma_a = 1.4826
//    median(|d| / p) over the static features with >= 5 px of it: an error of the estimated
//    translation direction turns each epipolar line about pi(R x0), moving a point across its
//    line in proportion to its parallax, so near objects (a parked car) see more of it than the far
//    facades that dominate S; flow / reprojection: median |r| / 1.1774, the median of a 2-D
//    normal's norm). S contains
//    the undetected movers and bad tracks too, which the median ignores. combineBaseline()
//    records that test in the decision (FeatureDecision::baseline) and makes a candidate that
//    fails it kDynamic; features outside regions keep their two-frame class (a drifting
//    background track is not worth a dropped feature). The front-end also grows the RANSAC
//    consensus thresholds of E, H and PnP by sqrt(n): with a fixed 1 px, PnP failed its
//    inlier-ratio check on 10-frame baselines and left near cars to the epipolar test. It
//    passes the camera motion over the n frames in as known_motion where it has one (the
//    chain of the two-frame motions, frontend.h): the static points still tracked n frames
//    back are mostly far, and their own PnP traded translation for rotation.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vision/camera_model.h"

namespace canyon::vision {

struct DynamicFilterOptions {
  double epipolar_threshold_px = 1.0;      ///< candidates beyond are dynamic, px
  double reprojection_threshold_px = 2.0;  ///< PnP-model motion test for candidates, px
  double motion_threshold_px = 1.25;       ///< zero-flow / homography residual for candidates, px
                                           ///< (KLT noise is 0.1-0.3 px; 1.25 balanced precision
                                           ///< and recall on vtest.avi, docs/vision.md)
  double outlier_threshold_scale = 1.5;    ///< thresholds for features outside regions, factor
  double ransac_threshold_px = 1.0;        ///< RANSAC inlier distance for F, H and PnP, px
  double ransac_confidence = 0.995;
  double zero_flow_px = 0.3;               ///< median static flow below: camera still, px
  double degenerate_parallax_px = 1.0;     ///< homography residual at the quantile below, px
  double degenerate_quantile = 0.7;
  double min_cheirality_parallax_px = 2.0; ///< cheirality test abstains below, px
  int min_static = 12;                     ///< static features needed to build a model
  int min_pnp = 10;                        ///< static stereo features needed for PnP
  double noise_sigmas = 0.0;               ///< > 0: every limit is at least this many robust
                                           ///< sigmas of the static set's residuals (step 4)
  bool reprojection_decides = true;        ///< where the reprojection test ran, the epipolar
                                           ///< distance is recorded but does not decide (3.)
  bool reprojection_anisotropic = true;   ///< depth-noise allowance along the epipolar line only
  bool reprojection_both_ways = true;      ///< also test the current stereo point moved back;
                                           ///< dynamic only if both directions fail
  // Object-level test (step 5, objectLevelTest()); used by the front-end after step 4.
  bool object_test = false;                ///< pool the residuals of one region (one object)
  int object_min_features = 6;             ///< tested candidates a region needs
  double object_agreement = 0.8;           ///< fraction of them on the side of the pooled
                                           ///< residual (a box's background does not agree)
  double object_chi = 3.44;                ///< pooled |z| sqrt(n) / (1.2533 sigma_z) limit
                                           ///< (sqrt of chi2(2) at p = 0.0027, 3 sigma)
  double object_min_z = 0.2;               ///< and pooled |z| at least this (model errors are
                                           ///< common to one object: they do not average out)
};

enum class FeatureClass : uint8_t {
  kNew,            ///< first observation: no flow to test
  kStatic,         ///< outside every region, consistent with the camera motion
  kCandidateKept,  ///< inside a region, passed both tests (a parked car, a standing person)
  kDynamic,        ///< inside a region, failed a test: confirmed dynamic
  kOutlier,        ///< outside every region, failed a test
  kUnverified,     ///< no camera-motion model this frame (too few static features)
};


enum class MotionModel : uint8_t { kNone, kZeroFlow, kHomography, kEpipolar };

enum class MotionTest : uint8_t {
  kNone,          ///< not run
  kFlow,          ///< |x1 - H x0| with H = I (zero flow) or the fitted homography
  kReprojection,  ///< against pi(R P0 + t) from PnP and the stereo point
  kCheirality,    ///< sign of the depths triangulated with (R, t)
};

struct FilterFeature {
  uint64_t id = 0;
  bool has_prev = false;
  Eigen::Vector2d xn_prev = Eigen::Vector2d::Zero();  ///< undistorted normalised, previous frame
  Eigen::Vector2d xn_cur = Eigen::Vector2d::Zero();   ///< undistorted normalised, current frame
  uint8_t region = 0;                                  ///< mask label at the current pixel
  std::optional<Eigen::Vector3d> p_prev_c;             ///< stereo point, previous camera frame, m
  double depth_sigma_m = 0.0;                          ///< its depth standard deviation, m
  std::optional<Eigen::Vector3d> p_cur_c;              ///< stereo point, current camera frame, m
  double depth_sigma_cur_m = 0.0;                      ///< its depth standard deviation, m
};

/// The dual validation over a longer baseline (step 4), as recorded in a decision.
struct BaselineTest {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int frames = 0;                    ///< baseline in frames; 0: not run
  MotionModel model = MotionModel::kNone;
  double epipolar_px = kNaN, epipolar_limit_px = kNaN;
  double motion_px = kNaN, motion_limit_px = kNaN;
  MotionTest motion_test = MotionTest::kNone;
  bool epipolar_failed = false;
  bool motion_failed = false;
  /// Where the reprojection test ran, it decides alone: over several frames the epipolar
  /// distance of NEAR static points (large flow) grows with the error of the estimated motion
  /// direction, which the static set (mostly far, small flow) does not show in its spread; on
  /// the simulator it flagged 29 % of the parked-car features, the reprojection test 0.2 %.
  bool epipolar_decides = true;  ///< false: the reprojection test ran and decides alone
  /// The motion residual normalised by its limit (ellipse axes), image orientation: |z| > 1
  /// is "failed"; NaN without a flow / reprojection test.
  Eigen::Vector2d motion_z = Eigen::Vector2d::Constant(kNaN);
  bool failed() const { return motion_failed || (epipolar_failed && epipolar_decides); }
};

struct FeatureDecision {
  uint64_t id = 0;
  FeatureClass cls = FeatureClass::kNew;
  uint8_t region = 0;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double epipolar_px = kNaN;        ///< distance to the epipolar line (kEpipolar model)
  double epipolar_limit_px = kNaN;  ///< the threshold it was compared with, px
  double motion_px = kNaN;          ///< motion-consistency residual (flow / reprojection), px
  double motion_limit_px = kNaN;    ///< the threshold it was compared with, px
  double depth0_m = kNaN;           ///< cheirality: triangulated depth in the previous frame
  /// Reprojection test: the residual's components along the depth direction (the epipolar
  /// line) and across it, and the shift that one sigma of stereo depth causes, px.
  double reprojection_along_px = kNaN, reprojection_across_px = kNaN, depth_shift_px = kNaN;
  MotionTest motion_test = MotionTest::kNone;
  bool epipolar_failed = false;
  bool motion_failed = false;
  BaselineTest baseline;            ///< the long-baseline test (frames 0: not run)
  bool epipolar_decides = true;     ///< false: the reprojection test ran and decides alone
  /// Signed motion residual (observed - predicted, forward direction), px; the direction of
  /// the depth shift (unit; the epipolar line) and the limit ellipse's semi-axes along it / across.
  Eigen::Vector2d motion_vec_px = Eigen::Vector2d::Constant(kNaN);
  Eigen::Vector2d along_dir = Eigen::Vector2d::Zero();
  double limit_along_px = kNaN, limit_across_px = kNaN;
  Eigen::Vector2d motion_z = Eigen::Vector2d::Constant(kNaN);  ///< motion_vec_px in limits (|z| > 1: failed)
  bool object_failed = false;       ///< flagged by the object-level test (step 5)
  double object_z = kNaN;           ///< that region's pooled |z| (NaN: test not run on it)
  /// The two-frame tests failed (the epipolar one only where it decides).
  bool twoFrameFailed() const { return motion_failed || (epipolar_failed && epipolar_decides); }
  /// Either test failed, on two frames or on the long baseline.
  bool anyFailed() const { return twoFrameFailed() || baseline.failed(); }
  /// e.g. "dynamic: epipolar 3.2 px > 1.0" or "kept candidate: epipolar 0.3, reprojection 0.8".
  std::string reason() const;
};

struct FilterResult {
  MotionModel model = MotionModel::kNone;
  int static_count = 0;               ///< |S|
  double median_static_flow_px = 0.0;
  double sigma_epipolar_px = 0.0;     ///< robust spread of S's residuals (noise_sigmas > 0)
  double sigma_motion_px = 0.0;       ///< the same for the flow / reprojection residual
  int f_inliers = 0;                  ///< RANSAC inliers of E/F among S (kEpipolar)
  bool pnp_ok = false;
  int pnp_inliers = 0;
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();      ///< undistorted pixels, x1^T F x0 = 0
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();  ///< undistorted pixels, x1 ~ H x0
  Eigen::Isometry3d T_c1_c0 = Eigen::Isometry3d::Identity();  ///< PnP camera motion, m
  Eigen::Matrix3d R_c1_c0 = Eigen::Matrix3d::Identity();      ///< rotation of the kEpipolar model
                                                              ///< (PnP, else the decomposed E)
  std::vector<FeatureDecision> decisions;           ///< same order as the input
  int count(FeatureClass c) const;
};

class DynamicFilter {
 public:
  /// Uses the camera's K to express residuals in pixels; features come undistorted.
  explicit DynamicFilter(const CameraModel& camera, DynamicFilterOptions options = {});
  /// known_motion: the camera motion T_c1_c0 from elsewhere (the front-end's chain of
  /// two-frame motions on long baselines); it replaces E and PnP in the homography and
  /// epipolar models (the model choice itself still comes from the static set's flow).
  FilterResult apply(const std::vector<FilterFeature>& features,
                     const std::optional<Eigen::Isometry3d>& known_motion = std::nullopt) const;
  const DynamicFilterOptions& options() const { return options_; }

 private:
  Eigen::Vector2d toPx(const Eigen::Vector2d& xn) const;
  void testFlow(const std::vector<FilterFeature>& in, FilterResult& r) const;
  void testEpipolar(const std::vector<FilterFeature>& in, const std::vector<std::size_t>& stat,
                    const std::optional<Eigen::Isometry3d>& known, FilterResult& r) const;
  void testPnpInHomography(const std::vector<FilterFeature>& in, const std::vector<std::size_t>& stat,
                           const std::optional<Eigen::Isometry3d>& known, FilterResult& r) const;
  /// Sets d's motion test to the reprojection residual against pi(R P0 + t); false (d
  /// untouched) without a usable stereo point.
  bool reprojectionTest(const FilterFeature& q, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                        FeatureDecision& d) const;
  /// The reprojection limit in the residual's direction: a along the epipolar line, c across.
  double reprojectionLimit(double r, double along, double across, double a, double c) const;
  /// noise_sigmas > 0: raises the limits to k robust sigmas of S's residuals, reclassifies.
  void applyNoiseFloor(const std::vector<FilterFeature>& in, FilterResult& r) const;

  double fx_, fy_, cx_, cy_;
  DynamicFilterOptions options_;
};

/// Records the long-baseline decision `far` (of a DynamicFilter::apply over `frames` frames,
/// model `model`) in d.baseline; a candidate failing it becomes kDynamic, and a candidate the
/// two-frame test could not verify (kUnverified) takes the long-baseline class. Features
/// outside regions keep their class.
void combineBaseline(FeatureDecision& d, const FeatureDecision& far, MotionModel model, int frames);

/// Step 5, the object-level test. A far object moving slowly (traffic along the line of sight
/// while we stand, a truck ahead at our speed) leaves each of its features below the limit, but
/// a rigid object moves them all the same way, while the per-feature noise (KLT, stereo depth)
/// is independent. Per region (mask label), over the candidates with a flow / reprojection
/// residual (the long-baseline one where it ran), each normalised by its own limit ellipse,
/// z_i (|z_i| > 1: the feature fails alone): m = component-wise median of z_i. Under the static
/// hypothesis m ~ N(0, (pi/2) sigma_z^2 / n I), sigma_z the robust spread of z over the static
/// set (times outlier_threshold_scale, its limits being that much looser; 1/3 without enough
/// of them). The region fails when |m| sqrt(n) / (1.2533 sigma_z) > object_chi, |m| >=
/// object_min_z (errors of the camera motion are common to all features of one object and do
/// not average out), at least object_min_features residuals, and object_agreement of them with
/// z_i . m > 0 (a box detector's region also holds background, whose residuals scatter). Its
/// candidates that agree and were kept become kDynamic (object_failed). Decisions of other
/// classes are untouched.
void objectLevelTest(std::vector<FeatureDecision>& decisions, const DynamicFilterOptions& options);

const char* toString(FeatureClass c);
const char* toString(MotionModel m);
/// Usable for estimation: kStatic and kCandidateKept.
inline bool usable(FeatureClass c) { return c == FeatureClass::kStatic || c == FeatureClass::kCandidateKept; }

}  // namespace canyon::vision
