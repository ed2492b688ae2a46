#include "vision/mask_propagation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace canyon::vision {
namespace {

float medianOf(std::vector<float> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void MaskPropagator::reset(const cv::Mat& mask, const std::vector<MaskAnchor>& features) {
  regions_.clear();
  motions_.clear();
  size_ = {};
  if (mask.empty()) return;
  CV_Assert(mask.type() == CV_8UC1);
  size_ = mask.size();
  std::array<bool, 256> present{};
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* row = mask.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x) present[row[x]] = true;
  }
  for (int label = 1; label < 256; ++label) {
    if (!present[static_cast<std::size_t>(label)]) continue;
    Region r;
    r.label = static_cast<uint8_t>(label);
    const cv::Mat bin = (mask == label);
    r.box = cv::boundingRect(bin);
    r.pixels = bin(r.box).clone();
    for (const MaskAnchor& a : features) {
      const int x = static_cast<int>(a.px.x), y = static_cast<int>(a.px.y);
      if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uchar>(y, x) == label) r.anchors.push_back(a);
    }
    regions_.push_back(std::move(r));
  }
}

RegionMotion MaskPropagator::fit(const Region& r, const std::vector<MaskAnchor>& current,
                                 const std::unordered_set<uint64_t>& moving) const {
  RegionMotion m;
  m.label = r.label;
  std::unordered_map<uint64_t, cv::Point2f> now;
  for (const MaskAnchor& a : current) now.emplace(a.id, a.px);
  std::vector<cv::Point2f> from, to, from_moving, to_moving;
  for (const MaskAnchor& a : r.anchors) {
    const auto it = now.find(a.id);
    if (it == now.end()) continue;
    from.push_back(a.px);
    to.push_back(it->second);
    if (moving.count(a.id)) {
      from_moving.push_back(a.px);
      to_moving.push_back(it->second);
    }
  }
  if (!from_moving.empty()) {
    from.swap(from_moving);
    to.swap(to_moving);
  }
  m.anchors = static_cast<int>(from.size());
  if (from.empty()) return m;
  if (from.size() >= 3) {
    std::vector<uchar> inl;
    const cv::Mat A = cv::estimateAffinePartial2D(from, to, inl, cv::RANSAC, options_.ransac_threshold_px);
    if (!A.empty()) {
      const double s = std::hypot(A.at<double>(0, 0), A.at<double>(1, 0));
      if (s >= options_.min_scale && s <= options_.max_scale) {
        m.fit = RegionFit::kSimilarity;
        m.A = cv::Matx23d(A.ptr<double>());
        return m;
      }
    }
  }
  std::vector<float> dx, dy;
  for (std::size_t i = 0; i < from.size(); ++i) {
    dx.push_back(to[i].x - from[i].x);
    dy.push_back(to[i].y - from[i].y);
  }
  m.fit = RegionFit::kShift;
  m.A = cv::Matx23d(1, 0, medianOf(dx), 0, 1, medianOf(dy));
  return m;
}

cv::Mat MaskPropagator::propagate(const std::vector<MaskAnchor>& current, const std::unordered_set<uint64_t>& moving) {
  motions_.clear();
  if (size_.empty()) return {};
  cv::Mat out(size_, CV_8U, cv::Scalar(0));
  const cv::Rect image(0, 0, size_.width, size_.height);
  for (const Region& r : regions_) {
    const RegionMotion m = fit(r, current, moving);
    motions_.push_back(m);
    // Warp only the region's box: destination box from the moved corners.
    const std::array<cv::Point2d, 4> corners = {cv::Point2d(r.box.x, r.box.y), cv::Point2d(r.box.br().x, r.box.y),
                                                cv::Point2d(r.box.x, r.box.br().y), cv::Point2d(r.box.br())};
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const cv::Point2d& c : corners) {
      const cv::Point2d q(m.A(0, 0) * c.x + m.A(0, 1) * c.y + m.A(0, 2), m.A(1, 0) * c.x + m.A(1, 1) * c.y + m.A(1, 2));
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    const int d = options_.dilate_px;
    const cv::Rect dst_box = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)) - d, static_cast<int>(std::floor(y0)) - d),
                                      cv::Point(static_cast<int>(std::ceil(x1)) + d + 1, static_cast<int>(std::ceil(y1)) + d + 1)) &
                             image;
    if (dst_box.empty()) continue;  // moved out of the image
    // Local map: dst_local = A (src_local + src_tl) - dst_tl.
    cv::Matx23d L = m.A;
    L(0, 2) += m.A(0, 0) * r.box.x + m.A(0, 1) * r.box.y - dst_box.x;
    L(1, 2) += m.A(1, 0) * r.box.x + m.A(1, 1) * r.box.y - dst_box.y;
    cv::Mat warped;
    cv::warpAffine(r.pixels, warped, L, dst_box.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    if (d > 0) cv::dilate(warped, warped, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * d + 1, 2 * d + 1)));
    out(dst_box).setTo(cv::Scalar(r.label), warped);
  }
  return out;
}

}  // namespace canyon::vision
