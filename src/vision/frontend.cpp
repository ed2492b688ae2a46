#include "vision/frontend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"
#include "vision/static_motion.h"

namespace canyon::vision {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

uint8_t labelAt(const cv::Mat& mask, const cv::Point2f& p) {
  if (mask.empty()) return 0;
  const int x = std::clamp(static_cast<int>(std::lround(p.x)), 0, mask.cols - 1);
  const int y = std::clamp(static_cast<int>(std::lround(p.y)), 0, mask.rows - 1);
  return mask.at<uchar>(y, x);
}

// The largest residual of a decision's two-frame and long-baseline tests in units of their
// limits (0 where none ran).
double limitRatio(const FeatureDecision& d) {
  double r = 0.0;
  auto add = [&r](double px, double limit) {
    if (std::isfinite(px) && std::isfinite(limit) && limit > 0.0) r = std::max(r, px / limit);
  };
  add(d.epipolar_px, d.epipolar_limit_px);
  add(d.motion_px, d.motion_limit_px);
  add(d.baseline.epipolar_px, d.baseline.epipolar_limit_px);
  add(d.baseline.motion_px, d.baseline.motion_limit_px);
  return r;
}

}  // namespace

const char* toString(MaskSource s) {
  switch (s) {
    case MaskSource::kNone: return "none";
    case MaskSource::kGiven: return "given";
    case MaskSource::kProvider: return "provider";
    case MaskSource::kPropagated: return "propagated";
  }
  return "?";
}

int FrontendFrame::count(FeatureClass c) const {
  return static_cast<int>(std::count_if(features.begin(), features.end(),
                                        [c](const FrameFeature& f) { return f.decision.cls == c; }));
}

Frontend::Frontend(CameraModel left, std::optional<CameraModel> right, const Eigen::Isometry3d& T_c0_c1,
                   FrontendOptions options)
    : left_(left), options_(options), tracker_(left, options.tracker), keyframes_(options.keyframe),
      filter_(left, options.filter), propagator_(options.propagation),
      far_filter_(left, [&] {
        DynamicFilterOptions o = options.filter;
        o.noise_sigmas = options.baseline_noise_sigmas;
        return o;
      }()) {
  if (right) stereo_.emplace(left, *right, T_c0_c1, options.stereo);
}

Frontend Frontend::fromCalibration(const Calibration& calib, FrontendOptions options) {
  if (calib.cameras.empty()) throw std::invalid_argument("calibration has no camera");
  const CameraCalibration& c0 = calib.cameras[0];
  std::optional<CameraModel> right;
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  if (calib.cameras.size() > 1) {
    right = CameraModel::fromCalibration(calib.cameras[1]);
    T_c0_c1 = c0.T_b_c.inverse() * calib.cameras[1].T_b_c;
  }
  return Frontend(CameraModel::fromCalibration(c0), right, T_c0_c1, options);
}

Frontend Frontend::fromCalibrationFile(const std::string& calib_yaml, FrontendOptions options) {
  const Calibration calib = config::readCalibration(calib_yaml);
  if (calib.cameras.empty()) throw InputError(calib_yaml, 0, "calibration lists no camera");
  try {
    return fromCalibration(calib, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(calib_yaml, 0, e.what());
  }
}

void Frontend::reset() {
  tracker_.reset();
  keyframes_.reset();
  propagator_ = MaskPropagator(options_.propagation);
  prev_.clear();
  history_.clear();
  links_.clear();
  dynamic_age_.clear();
  since_jump_.clear();
  moving_.clear();
  track_label_.clear();
  last_mask_.release();
  R_ck_kf_.reset();
}

std::vector<std::size_t> applyRegionSupport(std::vector<FrameFeature>& features, const FrontendOptions& o) {
  std::vector<std::size_t> promoted;
  if (o.region_support_ratio <= 0.0) return promoted;
  std::unordered_map<uint8_t, std::pair<int, int>> per_region;  // flagged, all
  for (const FrameFeature& f : features)
    if (f.region) {
      auto& c = per_region[f.region];
      c.first += f.cls() == FeatureClass::kDynamic;
      ++c.second;
    }
  for (std::size_t i = 0; i < features.size(); ++i) {
    FrameFeature& f = features[i];
    if (!f.region || f.cls() != FeatureClass::kCandidateKept) continue;
    const auto [flagged, all] = per_region[f.region];
    const int peers = all - 1;  // flagged ones are all peers: f itself is not flagged
    if (peers < o.region_support_min_peers || flagged < o.region_support_fraction * peers ||
        limitRatio(f.decision) < o.region_support_ratio)
      continue;
    f.decision.cls = FeatureClass::kDynamic;
    f.region_supported = true;
    promoted.push_back(i);
  }
  return promoted;
}

FrontendFrame Frontend::process(const StereoFrame& frame, const cv::Mat& mask,
                                const std::optional<Eigen::Matrix3d>& R_c1_c0) {
  const auto t_start = Clock::now();
  FrontendFrame out;
  out.stamp_ns = frame.stamp_ns;
  out.index = frame.index;
  if (!mask.empty() && (mask.size() != frame.left.size() || mask.type() != CV_8UC1)) {
    throw std::invalid_argument("dynamic-object mask must be CV_8UC1 of the image size");
  }

  // 1-3: tracking, new features, keyframe.
  tracker_.trackExisting(frame.left, R_c1_c0);
  cv::Mat detect_mask;
  if (!options_.detect_in_regions && !last_mask_.empty()) detect_mask = last_mask_ == 0;  // last frame's regions
  tracker_.replenish(detect_mask);
  out.tracker = tracker_.stats();
  const std::vector<Track>& tracks = tracker_.tracks();
  // Gyro rotation since the keyframe, while every frame since has one.
  if (R_c1_c0 && R_ck_kf_) R_ck_kf_ = *R_c1_c0 * *R_ck_kf_;
  else R_ck_kf_.reset();
  out.keyframe = keyframes_.update(frame.stamp_ns, tracks, left_.fy(), R_ck_kf_);
  if (out.keyframe.keyframe) R_ck_kf_ = Eigen::Matrix3d::Identity();
  out.timing.track_ms = msSince(t_start);

  // 4: the mask of this frame.
  const auto t_mask = Clock::now();
  std::vector<MaskAnchor> anchors;
  anchors.reserve(tracks.size());
  for (const Track& t : tracks) anchors.push_back({t.id, t.px});
  bool fresh = false;
  if (!mask.empty()) {
    out.mask = mask;
    out.mask_source = MaskSource::kGiven;
    fresh = true;
  } else if (out.keyframe.keyframe && provider_) {
    if (std::optional<cv::Mat> m = provider_(frame); m && !m->empty()) {
      if (m->size() != frame.left.size() || m->type() != CV_8UC1) {
        throw std::invalid_argument("mask provider returned a mask of the wrong size or type");
      }
      out.mask = *m;
      out.mask_source = MaskSource::kProvider;
      fresh = true;
    }
  }
  if (fresh && options_.mask_margin_px > 0) {  // max filter: each region grows by the margin
    const int k = 2 * options_.mask_margin_px + 1;
    cv::Mat grown;
    cv::dilate(out.mask, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
    out.mask = grown;
  }
  if (!fresh && !propagator_.empty()) {
    out.mask = propagator_.propagate(anchors, moving_);
    out.mask_source = MaskSource::kPropagated;
  }
  out.timing.mask_ms = msSince(t_mask);

  // 5: stereo, started at last frame's right position moved by the left flow.
  const auto t_stereo = Clock::now();
  std::vector<StereoMatch> matches;
  if (stereo_ && !frame.right.empty()) {
    std::vector<cv::Point2f> px, guess;
    px.reserve(tracks.size());
    guess.reserve(tracks.size());
    for (const Track& t : tracks) {
      px.push_back(t.px);
      const auto it = prev_.find(t.id);
      guess.push_back(it != prev_.end() && it->second.has_right ? it->second.px_right + (t.px - t.prev_px) : t.px);
    }
    matches = stereo_->match(tracker_.pyramid(), frame.right, px, &guess);
  }
  out.timing.stereo_ms = msSince(t_stereo);

  // 6: dynamic filter.
  const auto t_filter = Clock::now();
  std::vector<FilterFeature> in(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    FilterFeature& f = in[i];
    f.id = t.id;
    f.xn_cur = t.xn;
    f.region = labelAt(out.mask, t.px);
    if (options_.labels_by_track && !fresh) {
      if (const auto it = track_label_.find(t.id); it != track_label_.end()) f.region = it->second;
    }
    if (i < matches.size() && matches[i].valid) {
      f.p_cur_c = matches[i].p_c0;
      f.depth_sigma_cur_m = matches[i].depth_sigma_m;
    }
    if (const auto it = prev_.find(t.id); it != prev_.end() && t.length > 1) {
      f.has_prev = true;
      f.xn_prev = left_.pixelToNormalized({t.prev_px.x, t.prev_px.y});
      if (it->second.has_point) {
        f.p_prev_c = it->second.p_c;
        f.depth_sigma_m = it->second.depth_sigma_m;
      }
    }
  }
  FilterResult fr = filter_.apply(in);
  std::optional<Eigen::Isometry3d> link;  // this frame's metric motion, for the chain
  if (fr.pnp_ok) {
    link = fr.T_c1_c0;
  } else if (fr.model != MotionModel::kNone && options_.baseline_chain && options_.baseline_frames >= 2) {
    // Zero-flow frames and homography frames without PnP: the same PnP on the static set.
    std::vector<std::size_t> stat;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i].has_prev && in[i].region == 0) stat.push_back(i);
    const DynamicFilterOptions& fo = options_.filter;
    if (auto m = estimateStaticMotion(in, stat, fo.ransac_threshold_px / (0.5 * (left_.fx() + left_.fy())),
                                      fo.ransac_confidence, fo.min_pnp))
      link = m->T_c1_c0;
  }
  testBaseline(in, fr.decisions, out.baselines, link);
  objectLevelTest(fr.decisions, options_.filter);  // step 5 (off unless filter.object_test)
  out.model = fr.model;
  out.pnp_ok = fr.pnp_ok;
  out.T_c1_c0 = fr.T_c1_c0;

  // 7: output and bookkeeping for the next frame.
  std::unordered_map<uint64_t, PrevObs> next_prev;
  std::unordered_map<uint64_t, HistObs> next_hist;
  std::unordered_map<uint64_t, HoldState> next_age;
  std::unordered_map<uint64_t, int> next_since;
  std::unordered_set<uint64_t> next_moving;
  std::vector<uint64_t> drop;
  out.features.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    FrameFeature& o = out.features[i];
    o.id = t.id;
    o.track_length = t.length;
    o.px_left = t.px;
    o.xn_left = t.xn;
    o.flow_px = t.px - t.prev_px;
    o.region = in[i].region;
    o.decision = fr.decisions[i];
    PrevObs p;
    if (i < matches.size() && matches[i].valid) {
      const StereoMatch& m = matches[i];
      o.has_right = true;
      o.px_right = m.px_right;
      o.xn_right = m.xn_right;
      o.depth_m = m.depth_m;
      o.depth_sigma_m = m.depth_sigma_m;
      o.p_c = m.p_c0;
      ++out.stereo_matches;
      p = {m.px_right, true, m.p_c0, m.depth_sigma_m, true};
    }
    const FeatureDecision& d = o.decision;
    // The hold: a track confirmed dynamic dynamic_hold_min_run times stays dynamic for
    // dynamic_hold_frames while its tests pass. One failed step alone does not start it: a
    // single failed step followed by static-consistent ones is as often a slipped track as a
    // pause.
    const auto a = dynamic_age_.find(t.id);
    if (d.cls == FeatureClass::kDynamic) {
      // A flag by the long baseline alone is motion accumulated over steps that each passed
      // (with the rebase the baseline starts after the last failed step): it confirms by itself.
      const bool accumulated = options_.baseline_rebase && !d.twoFrameFailed() && d.baseline.failed();
      const int weight = accumulated ? options_.dynamic_hold_min_run : 1;
      next_age[t.id] = {0, (a != dynamic_age_.end() ? a->second.run : 0) + weight};
    } else if (a != dynamic_age_.end()) {
      const int age = a->second.age + 1;
      if (d.cls == FeatureClass::kCandidateKept && age <= options_.dynamic_hold_frames &&
          a->second.run >= options_.dynamic_hold_min_run) {
        o.decision.cls = FeatureClass::kDynamic;
        o.held = true;
      }
      if (age <= options_.dynamic_hold_frames) next_age[t.id] = {age, a->second.run};
    }
    // Frames since the last step that failed a two-frame test (baseline_rebase).
    if (d.twoFrameFailed()) next_since[t.id] = 0;
    else if (const auto j = since_jump_.find(t.id); j != since_jump_.end() && j->second < options_.baseline_frames)
      next_since[t.id] = j->second + 1;
    if (d.twoFrameFailed() || (o.region && d.baseline.failed()) || d.object_failed || o.held)
      next_moving.insert(t.id);
    const bool gone = (options_.drop_outliers && o.decision.cls == FeatureClass::kOutlier) ||
                      (options_.drop_dynamic && o.decision.cls == FeatureClass::kDynamic);
    if (gone) drop.push_back(t.id);
    else {
      next_prev.emplace(t.id, p);
      next_hist.emplace(t.id, HistObs{t.xn, p.p_c, p.depth_sigma_m, p.has_point});
    }
  }
  for (const std::size_t i : applyRegionSupport(out.features, options_))  // flags added
    if (options_.drop_dynamic) {
      drop.push_back(out.features[i].id);
      next_prev.erase(out.features[i].id);
      next_hist.erase(out.features[i].id);
    }
  if (options_.baseline_frames >= 2) {
    history_.push_back(std::move(next_hist));
    links_.push_back(link);
    while (static_cast<int>(history_.size()) > options_.baseline_frames) history_.pop_front(), links_.pop_front();
  }
  if (fresh) {
    propagator_.reset(out.mask, anchors);
    track_label_.clear();
    for (std::size_t i = 0; i < tracks.size(); ++i) track_label_[tracks[i].id] = in[i].region;
  }
  last_mask_ = out.mask;
  tracker_.drop(drop);
  prev_ = std::move(next_prev);
  dynamic_age_ = std::move(next_age);
  since_jump_ = std::move(next_since);
  moving_ = std::move(next_moving);
  out.timing.filter_ms = msSince(t_filter);
  out.timing.total_ms = msSince(t_start);
  return out;
}

void Frontend::testBaseline(const std::vector<FilterFeature>& in, std::vector<FeatureDecision>& decisions,
                            std::vector<BaselineMotion>& motions,
                            const std::optional<Eigen::Isometry3d>& link) const {
  const int n_hist = static_cast<int>(history_.size());
  const int max_age = std::min(options_.baseline_frames, n_hist);
  if (max_age < 2) return;
  // Age of each feature's oldest observation within the window (tracks are continuous: an id
  // seen a frames back was seen in every frame since).
  auto hist = [&](int age) -> const std::unordered_map<uint64_t, HistObs>& { return history_[n_hist - age]; };
  std::vector<int> age(in.size(), 0);
  std::vector<bool> wanted(max_age + 1, false);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i].has_prev) continue;
    // With baseline_rebase, no older than the track's last step that failed a two-frame test:
    // that step was judged (flagged) in its own frame, and a track that slipped once (a KLT
    // jump at an outline, a new corner's first step) would otherwise fail every baseline
    // spanning the slip; a mover keeps accumulating motion after it.
    int oldest = max_age;
    if (options_.baseline_rebase)
      if (const auto j = since_jump_.find(in[i].id); j != since_jump_.end()) oldest = std::min(oldest, j->second + 1);
    for (int a = oldest; a >= 2; --a)
      if (hist(a).count(in[i].id)) {
        age[i] = a;
        break;
      }
    if (age[i] >= 2 && in[i].region) wanted[age[i]] = true;
  }
  for (int a = 2; a <= max_age; ++a) {
    if (!wanted[a]) continue;  // no candidate needs this baseline
    const auto& h = hist(a);
    std::vector<FilterFeature> far(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      far[i].id = in[i].id;
      far[i].xn_cur = in[i].xn_cur;
      far[i].region = in[i].region;
      far[i].p_cur_c = in[i].p_cur_c;
      far[i].depth_sigma_cur_m = in[i].depth_sigma_cur_m;
      if (!in[i].has_prev) continue;
      const auto it = h.find(in[i].id);
      if (it == h.end()) continue;
      far[i].has_prev = true;
      far[i].xn_prev = it->second.xn;
      if (it->second.has_point) {
        far[i].p_prev_c = it->second.p_c;
        far[i].depth_sigma_m = it->second.depth_sigma_m;
      }
    }
    // The fixed limits are the two-frame ones grown like a random walk of per-frame tracking
    // errors (sqrt(a)); the static set's spread can raise them further (noise_sigmas).
    DynamicFilterOptions fo = far_filter_.options();
    const double g = std::sqrt(static_cast<double>(a));
    fo.epipolar_threshold_px *= g;
    fo.reprojection_threshold_px *= g;
    fo.motion_threshold_px *= g;
    fo.ransac_threshold_px *= g;  // the consensus of E, H and PnP over the same noise
    // The camera motion over the a frames: the two-frame motions chained where every frame has
    // one. Each was fitted on that frame's whole static set, near points included; the static
    // points still tracked a frames back are mostly the far ones, whose PnP can trade a
    // sideways or vertical translation for a small rotation (0.1-0.5 m on the simulator),
    // an error that grows like 1/Z on near objects (docs/vision.md).
    std::optional<Eigen::Isometry3d> chain;
    if (options_.baseline_chain && link) {
      chain = *link;
      for (int k = n_hist - 1; k > n_hist - a && chain; --k)
        chain = links_[k] ? std::optional<Eigen::Isometry3d>(*chain * *links_[k]) : std::nullopt;
    }
    const FilterResult fr = DynamicFilter(left_, fo).apply(far, chain);
    motions.push_back({a, fr.model, fr.pnp_ok, chain.has_value(), fr.T_c1_c0, fr.static_count});
    for (std::size_t i = 0; i < in.size(); ++i)
      if (age[i] == a) combineBaseline(decisions[i], fr.decisions[i], fr.model, a);
  }
}

}  // namespace canyon::vision
