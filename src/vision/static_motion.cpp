#include "vision/static_motion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace canyon::vision {

std::optional<StaticMotion> estimateStaticMotion(const std::vector<FilterFeature>& in,
                                                 const std::vector<std::size_t>& idx, double threshold_n,
                                                 double confidence, int min_points) {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (std::size_t i : idx) {
    if (!in[i].has_prev || !in[i].p_prev_c) continue;
    const Eigen::Vector3d& p = *in[i].p_prev_c;
    obj.emplace_back(p.x(), p.y(), p.z());
    img.emplace_back(in[i].xn_cur.x(), in[i].xn_cur.y());
  }
  if (static_cast<int>(obj.size()) < min_points) return std::nullopt;
  const cv::Mat I3 = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec, Rcv;
  std::vector<int> inl;
  if (!cv::solvePnPRansac(obj, img, I3, cv::noArray(), rvec, tvec, false, 200, static_cast<float>(threshold_n),
                          confidence, inl, cv::SOLVEPNP_ITERATIVE) ||
      2 * inl.size() < obj.size() || static_cast<int>(inl.size()) < min_points)
    return std::nullopt;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(Rcv, R);
  cv::cv2eigen(tvec, t);
  StaticMotion m;
  m.T_c1_c0.linear() = R;
  m.T_c1_c0.translation() = t;
  m.inliers = static_cast<int>(inl.size());
  return m;
}

}  // namespace canyon::vision
