#include "vision/stereo_matcher.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/video/tracking.hpp>

#include "vision/feature_tracker.h"

namespace canyon::vision {
namespace {

Eigen::Vector2d rectify(const Eigen::Matrix3d& R_r_c, const Eigen::Vector2d& xn) {
  const Eigen::Vector3d b = R_r_c * Eigen::Vector3d(xn.x(), xn.y(), 1.0);
  return b.head<2>() / b.z();
}

}  // namespace

StereoMatcher::StereoMatcher(CameraModel left, CameraModel right, const Eigen::Isometry3d& T_c0_c1,
                             StereoOptions options)
    : left_(std::move(left)), right_(std::move(right)), options_(options) {
  const Eigen::Vector3d t = T_c0_c1.translation();
  baseline_m_ = t.norm();
  if (!(baseline_m_ > 1e-6)) throw std::invalid_argument("stereo baseline must be positive");
  const Eigen::Vector3d e1 = t / baseline_m_;
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitZ().cross(e1);
  if (e2.norm() < 1e-6) throw std::invalid_argument("stereo baseline along the optical axis");
  e2.normalize();
  const Eigen::Vector3d e3 = e1.cross(e2);
  R_r_c0_.row(0) = e1.transpose();
  R_r_c0_.row(1) = e2.transpose();
  R_r_c0_.row(2) = e3.transpose();
  R_r_c1_ = R_r_c0_ * T_c0_c1.rotation();
}

Eigen::Vector2d StereoMatcher::rectifyLeft(const Eigen::Vector2d& xn_c0) const { return rectify(R_r_c0_, xn_c0); }
Eigen::Vector2d StereoMatcher::rectifyRight(const Eigen::Vector2d& xn_c1) const { return rectify(R_r_c1_, xn_c1); }

std::vector<StereoMatch> StereoMatcher::match(const std::vector<cv::Mat>& left_pyramid, const cv::Mat& right_image,
                                              const std::vector<cv::Point2f>& left_px,
                                              const std::vector<cv::Point2f>* right_guess) const {
  std::vector<StereoMatch> out(left_px.size());
  if (left_px.empty() || right_image.empty() || left_pyramid.empty()) return out;
  CV_Assert(right_image.type() == CV_8UC1);
  // buildOpticalFlowPyramid stores image and derivative per level: levels = size/2 - 1.
  const int left_levels = static_cast<int>(left_pyramid.size()) / 2 - 1;
  const int levels = std::max(0, std::min(options_.klt_levels, left_levels));
  const std::vector<cv::Mat> right_pyr = buildPyramid(right_image, options_.klt_window_px, levels);
  std::vector<cv::Point2f> pr = right_guess && right_guess->size() == left_px.size() ? *right_guess : left_px;
  std::vector<cv::Point2f> pl_back = left_px;
  std::vector<uchar> st, st_back;
  std::vector<float> err;
  const cv::Size win(options_.klt_window_px, options_.klt_window_px);
  const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(left_pyramid, right_pyr, left_px, pr, st, err, win, levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  cv::calcOpticalFlowPyrLK(right_pyr, left_pyramid, pr, pl_back, st_back, err, win, levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const double f = focal();
  const auto b = static_cast<float>(options_.border_px);
  const auto w = static_cast<float>(right_image.cols) - 1.f - b, h = static_cast<float>(right_image.rows) - 1.f - b;
  for (std::size_t i = 0; i < left_px.size(); ++i) {
    StereoMatch& m = out[i];
    m.px_right = pr[i];
    if (!st[i] || pr[i].x < b || pr[i].y < b || pr[i].x > w || pr[i].y > h) {
      m.reject = StereoReject::kKlt;
      continue;
    }
    if (!st_back[i] || cv::norm(pl_back[i] - left_px[i]) > options_.fb_threshold_px) {
      m.reject = StereoReject::kForwardBackward;
      continue;
    }
    const Eigen::Vector2d xn_l = left_.pixelToNormalized({left_px[i].x, left_px[i].y});
    m.xn_right = right_.pixelToNormalized({pr[i].x, pr[i].y});
    const Eigen::Vector2d rl = rectifyLeft(xn_l), rr = rectifyRight(m.xn_right);
    m.dy_px = f * (rl.y() - rr.y());
    m.disparity_px = f * (rl.x() - rr.x());
    if (std::abs(m.dy_px) > options_.max_epipolar_px) {
      m.reject = StereoReject::kEpipolar;
      continue;
    }
    if (m.disparity_px < options_.min_disparity_px) {
      m.reject = StereoReject::kDisparity;
      continue;
    }
    const double z_r = f * baseline_m_ / m.disparity_px;
    m.p_c0 = R_r_c0_.transpose() * (z_r * Eigen::Vector3d(rl.x(), rl.y(), 1.0));
    m.depth_m = m.p_c0.z();
    m.depth_sigma_m = z_r * z_r * options_.disparity_sigma_px / (f * baseline_m_);
    if (!(m.depth_m >= options_.min_depth_m && m.depth_m <= options_.max_depth_m)) {
      m.reject = StereoReject::kDepthRange;
      continue;
    }
    m.valid = true;
    m.reject = StereoReject::kNone;
  }
  return out;
}

}  // namespace canyon::vision
