#include "vision/camera_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace canyon::vision {

CameraModel::CameraModel(int width, int height, double fx, double fy, double cx, double cy,
                         DistortionModel model, std::vector<double> coeffs)
    : width_(width), height_(height), fx_(fx), fy_(fy), cx_(cx), cy_(cy), model_(model),
      coeffs_(std::move(coeffs)) {
  if (!(fx_ > 0.0) || !(fy_ > 0.0)) throw std::invalid_argument("focal length must be positive");
  const std::size_t n = coeffs_.size();
  const bool ok = (model_ == DistortionModel::kNone && n == 0) ||
                  (model_ == DistortionModel::kRadTan && (n == 4 || n == 5)) ||
                  (model_ == DistortionModel::kEquidistant && n == 4);
  if (!ok) {
    throw std::invalid_argument("wrong number of distortion coefficients: " + std::to_string(n));
  }
  if (model_ == DistortionModel::kRadTan && n == 4) coeffs_.push_back(0.0);  // k3 = 0
}

CameraModel CameraModel::fromCalibration(const CameraCalibration& c) {
  if (c.model != "pinhole") {
    throw std::invalid_argument("camera " + c.name + ": unsupported model '" + c.model + "'");
  }
  DistortionModel m;
  if (c.distortion == "radtan") m = DistortionModel::kRadTan;
  else if (c.distortion == "equidistant") m = DistortionModel::kEquidistant;
  else if (c.distortion == "none") m = DistortionModel::kNone;
  else throw std::invalid_argument("camera " + c.name + ": unsupported distortion '" + c.distortion + "'");
  std::vector<double> d = c.dist;
  // A radtan camera stored without coefficients is undistorted (rectified images, e.g. KITTI).
  if (m == DistortionModel::kRadTan && d.empty()) m = DistortionModel::kNone;
  try {
    return CameraModel(c.width, c.height, c.fx, c.fy, c.cx, c.cy, m, std::move(d));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("camera " + c.name + ": " + e.what());
  }
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const {
  const double x = xn.x(), y = xn.y();
  switch (model_) {
    case DistortionModel::kNone:
      if (J) J->setIdentity();
      return xn;
    case DistortionModel::kRadTan: {
      const double k1 = coeffs_[0], k2 = coeffs_[1], p1 = coeffs_[2], p2 = coeffs_[3], k3 = coeffs_[4];
      const double r2 = x * x + y * y;
      const double g = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
      if (J) {
        const double dg = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // dg/d(r2)
        (*J)(0, 0) = g + 2.0 * x * x * dg + 2.0 * p1 * y + 6.0 * p2 * x;
        (*J)(0, 1) = 2.0 * x * y * dg + 2.0 * p1 * x + 2.0 * p2 * y;
        (*J)(1, 0) = (*J)(0, 1);
        (*J)(1, 1) = g + 2.0 * y * y * dg + 6.0 * p1 * y + 2.0 * p2 * x;
      }
      return {g * x + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
              g * y + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
    }
    case DistortionModel::kEquidistant: {
      const double r = xn.norm();
      if (r < 1e-10) {  // s -> 1 and ds/dr -> 0 at the centre
        if (J) J->setIdentity();
        return xn;
      }
      const double k1 = coeffs_[0], k2 = coeffs_[1], k3 = coeffs_[2], k4 = coeffs_[3];
      const double th = std::atan(r), t2 = th * th;
      const double poly = 1.0 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)));
      const double thd = th * poly;
      const double s = thd / r;
      if (J) {
        const double dthd_dth = 1.0 + t2 * (3.0 * k1 + t2 * (5.0 * k2 + t2 * (7.0 * k3 + t2 * 9.0 * k4)));
        const double dthd_dr = dthd_dth / (1.0 + r * r);
        const double ds_dr = (dthd_dr * r - thd) / (r * r);
        *J = s * Eigen::Matrix2d::Identity() + (ds_dr / r) * xn * xn.transpose();
      }
      return s * xn;
    }
  }
  return xn;
}

Eigen::Vector2d CameraModel::normalizedToPixel(const Eigen::Vector2d& xn, Eigen::Matrix2d* J_uv_xn) const {
  const Eigen::Vector2d xd = distort(xn, J_uv_xn);
  if (J_uv_xn) {
    J_uv_xn->row(0) *= fx_;
    J_uv_xn->row(1) *= fy_;
  }
  return {fx_ * xd.x() + cx_, fy_ * xd.y() + cy_};
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_c,
                                                    Eigen::Matrix<double, 2, 3>* J_uv_p) const {
  if (!(p_c.z() > kMinDepth)) return std::nullopt;
  const double iz = 1.0 / p_c.z();
  const Eigen::Vector2d xn(p_c.x() * iz, p_c.y() * iz);
  if (!J_uv_p) return normalizedToPixel(xn);
  Eigen::Matrix2d J_uv_xn;
  const Eigen::Vector2d uv = normalizedToPixel(xn, &J_uv_xn);
  Eigen::Matrix<double, 2, 3> J_xn_p;
  J_xn_p << iz, 0.0, -xn.x() * iz, 0.0, iz, -xn.y() * iz;
  *J_uv_p = J_uv_xn * J_xn_p;
  return uv;
}

Eigen::Vector2d CameraModel::pixelToNormalized(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xd((uv.x() - cx_) / fx_, (uv.y() - cy_) / fy_);
  if (model_ == DistortionModel::kNone) return xd;
  Eigen::Vector2d xn = xd;
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d e = distort(xn, &J) - xd;
    if (e.squaredNorm() < 1e-24) break;
    const double det = J.determinant();
    if (std::abs(det) < 1e-12) break;  // fold of the distortion model: keep the last estimate
    xn -= J.inverse() * e;
  }
  return xn;
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xn = pixelToNormalized(uv);
  return Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
}

std::vector<Eigen::Vector2d> CameraModel::undistortPoints(const std::vector<cv::Point2f>& uv) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(uv.size());
  for (const auto& p : uv) out.push_back(pixelToNormalized({p.x, p.y}));
  return out;
}

Eigen::Vector2d CameraModel::pixelToUndistortedPixel(const Eigen::Vector2d& uv) const {
  if (model_ == DistortionModel::kNone) return uv;
  const Eigen::Vector2d xn = pixelToNormalized(uv);
  return {fx_ * xn.x() + cx_, fy_ * xn.y() + cy_};
}

}  // namespace canyon::vision
