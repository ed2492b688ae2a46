#include "vision/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace canyon::vision {
namespace {

cv::Point2f toCv(const Eigen::Vector2d& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

bool inside(const cv::Point2f& p, const cv::Size& s, int border) {
  const auto b = static_cast<float>(border);
  return p.x >= b && p.y >= b && p.x < static_cast<float>(s.width) - b && p.y < static_cast<float>(s.height) - b;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<cv::Mat> buildPyramid(const cv::Mat& image, int window_px, int levels) {
  std::vector<cv::Mat> pyr;
  cv::buildOpticalFlowPyramid(image, pyr, cv::Size(window_px, window_px), levels, true);
  return pyr;
}

FeatureTracker::FeatureTracker(CameraModel camera, TrackerOptions options)
    : camera_(std::move(camera)), options_(options) {}

void FeatureTracker::reset() {
  tracks_.clear();
  pyramid_.clear();
  prev_pyramid_.clear();
  image_.release();
  stats_ = {};
}

const std::vector<Track>& FeatureTracker::track(const cv::Mat& image, const std::optional<Eigen::Matrix3d>& R_c1_c0,
                                                const cv::Mat& detect_mask) {
  trackExisting(image, R_c1_c0);
  replenish(detect_mask);
  return tracks_;
}

void FeatureTracker::trackExisting(const cv::Mat& image, const std::optional<Eigen::Matrix3d>& R_c1_c0) {
  CV_Assert(image.type() == CV_8UC1);
  stats_ = {};
  std::swap(prev_pyramid_, pyramid_);
  pyramid_ = buildPyramid(image, options_.klt_window_px, options_.klt_levels);
  image_ = image;
  stats_.previous = static_cast<int>(tracks_.size());
  if (tracks_.empty() || prev_pyramid_.empty()) {
    tracks_.clear();
    return;
  }
  std::vector<cv::Point2f> p0, p1, p0_back;
  p0.reserve(tracks_.size());
  for (const Track& t : tracks_) p0.push_back(t.px);
  p1 = p0;
  if (R_c1_c0) {  // rotation-only prediction: a point at infinity keeps its bearing
    for (std::size_t i = 0; i < p0.size(); ++i) {
      const Eigen::Vector2d xn = camera_.pixelToNormalized({p0[i].x, p0[i].y});
      if (auto uv = camera_.project(*R_c1_c0 * Eigen::Vector3d(xn.x(), xn.y(), 1.0))) p1[i] = toCv(*uv);
    }
  }
  const cv::Size win(options_.klt_window_px, options_.klt_window_px);
  const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options_.klt_iterations, 0.01);
  std::vector<uchar> st, st_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid_, p0, p1, st, err, win, options_.klt_levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  p0_back = p0;
  cv::calcOpticalFlowPyrLK(pyramid_, prev_pyramid_, p1, p0_back, st_back, err, win, options_.klt_levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  const double fb2 = options_.fb_threshold_px * options_.fb_threshold_px;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!st[i] || !inside(p1[i], image.size(), options_.border_px)) {
      ++stats_.klt_lost;
      continue;
    }
    const cv::Point2f d = p0_back[i] - p0[i];
    if (!st_back[i] || static_cast<double>(d.dot(d)) > fb2) {
      ++stats_.fb_rejected;
      continue;
    }
    Track t = tracks_[i];
    t.prev_px = t.px;
    t.px = p1[i];
    t.xn = camera_.pixelToNormalized({t.px.x, t.px.y});
    ++t.length;
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
  if (options_.ransac) ransacReject();
}

void FeatureTracker::ransacReject() {
  if (tracks_.size() < 8) return;
  std::vector<cv::Point2f> a, b;
  std::vector<double> flow;
  for (const Track& t : tracks_) {
    a.push_back(toCv(camera_.pixelToUndistortedPixel({t.prev_px.x, t.prev_px.y})));
    b.push_back(toCv(camera_.pixelToUndistortedPixel({t.px.x, t.px.y})));
    flow.push_back(cv::norm(b.back() - a.back()));
  }
  // Without motion every skew-symmetric F fits: RANSAC would pick one at random.
  if (median(flow) < options_.ransac_min_flow_px) return;
  std::vector<uchar> inl;
  const cv::Mat F = cv::findFundamentalMat(a, b, cv::FM_RANSAC, options_.ransac_threshold_px,
                                           options_.ransac_confidence, inl);
  if (F.empty() || inl.size() != tracks_.size()) return;
  stats_.ransac_ran = true;
  std::vector<Track> kept;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (inl[i]) kept.push_back(tracks_[i]);
  }
  stats_.ransac_inliers = static_cast<int>(kept.size());
  stats_.ransac_outliers = static_cast<int>(tracks_.size() - kept.size());
  tracks_ = std::move(kept);
}

void FeatureTracker::drop(const std::vector<uint64_t>& ids) {
  if (ids.empty()) return;
  const std::unordered_set<uint64_t> gone(ids.begin(), ids.end());
  std::erase_if(tracks_, [&](const Track& t) { return gone.count(t.id) > 0; });
}

void FeatureTracker::replenish(const cv::Mat& detect_mask) {
  const int need = options_.max_features - static_cast<int>(tracks_.size());
  if (need <= 0 || image_.empty()) return;
  cv::Mat mask;
  if (detect_mask.empty()) mask = cv::Mat(image_.size(), CV_8U, cv::Scalar(255));
  else mask = (detect_mask != 0);
  const int b = options_.border_px;
  mask.rowRange(0, std::min(b, mask.rows)).setTo(0);
  mask.rowRange(std::max(0, mask.rows - b), mask.rows).setTo(0);
  mask.colRange(0, std::min(b, mask.cols)).setTo(0);
  mask.colRange(std::max(0, mask.cols - b), mask.cols).setTo(0);
  const int radius = static_cast<int>(std::lround(options_.min_distance_px));
  const int cols = std::max(1, options_.grid_cols), rows = std::max(1, options_.grid_rows);
  std::vector<int> count(static_cast<std::size_t>(cols * rows), 0);
  auto cellOf = [&](const cv::Point2f& p) {
    const int cx = std::clamp(static_cast<int>(p.x * static_cast<float>(cols) / static_cast<float>(image_.cols)), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(p.y * static_cast<float>(rows) / static_cast<float>(image_.rows)), 0, rows - 1);
    return static_cast<std::size_t>(cy * cols + cx);
  };
  for (const Track& t : tracks_) {
    cv::circle(mask, t.px, radius, cv::Scalar(0), cv::FILLED);
    ++count[cellOf(t.px)];
  }
  // One detection over the whole image, so the quality floor is global (a blank sky cell gets
  // nothing rather than its noise), then bucketing by cell, strongest first.
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(image_, corners, 4 * options_.max_features, options_.quality_level,
                          options_.min_distance_px, mask, 3, false);
  // Second pass at twice the share: textured cells make up for blank ones.
  const int cap = (options_.max_features + cols * rows - 1) / (cols * rows);
  std::vector<uchar> taken(corners.size(), 0);
  int added = 0;
  for (int pass_cap : {cap, 2 * cap}) {
    for (std::size_t i = 0; i < corners.size() && added < need; ++i) {
      int& n = count[cellOf(corners[i])];
      if (taken[i] || n >= pass_cap) continue;
      ++n;
      taken[i] = 1;
      Track t;
      t.id = next_id_++;
      t.px = t.prev_px = corners[i];
      t.xn = camera_.pixelToNormalized({corners[i].x, corners[i].y});
      tracks_.push_back(t);
      ++added;
    }
  }
  stats_.detected = added;
}

}  // namespace canyon::vision
