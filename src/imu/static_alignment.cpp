#include "imu/static_alignment.h"

#include <cmath>

#include <Eigen/Geometry>

#include "common/geodesy.h"

namespace canyon::imu {
namespace {

Eigen::Matrix3d rotZYX(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Prefix sums of a per-sample 6-vector and its square, for window means and variances in O(1).
struct Prefix {
  std::vector<Eigen::Matrix<double, 6, 1>> sum, sq;
  explicit Prefix(const ImuSamples& s) : sum(s.size() + 1), sq(s.size() + 1) {
    sum[0].setZero();
    sq[0].setZero();
    for (std::size_t k = 0; k < s.size(); ++k) {
      Eigen::Matrix<double, 6, 1> x;
      x << s[k].gyro_b, s[k].accel_b;
      sum[k + 1] = sum[k] + x;
      sq[k + 1] = sq[k] + x.cwiseAbs2();
    }
  }
  void stats(std::size_t b, std::size_t e, Eigen::Matrix<double, 6, 1>& mean, Eigen::Matrix<double, 6, 1>& sd) const {
    const double n = static_cast<double>(e - b);
    mean = (sum[e] - sum[b]) / n;
    const Eigen::Matrix<double, 6, 1> var = (sq[e] - sq[b]) / n - mean.cwiseAbs2();
    sd = (var.cwiseMax(0.0) * (n / std::max(n - 1.0, 1.0))).cwiseSqrt();
  }
};

}  // namespace

std::optional<StaticAlignment> alignStatic(const ImuSamples& s, std::size_t begin, std::size_t end,
                                           const AlignmentOptions& opt) {
  if (end > s.size() || end < begin + 2) return std::nullopt;
  const Prefix pre(s);
  Eigen::Matrix<double, 6, 1> mean, sd;
  pre.stats(begin, end, mean, sd);
  StaticAlignment a;
  a.samples = end - begin;
  a.mean_gyro = mean.head<3>();
  a.mean_accel = mean.tail<3>();
  a.gyro_std = sd.head<3>();
  a.accel_std = sd.tail<3>();
  a.accel_norm = a.mean_accel.norm();
  if (a.accel_norm < 1.0) return std::nullopt;  // no gravity: not a static accelerometer
  const Eigen::Vector3d& f = a.mean_accel;
  a.roll = std::atan2(f.y(), f.z());
  a.pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  a.R_w_b = rotZYX(opt.yaw.value_or(0.0), a.pitch, a.roll);

  a.gyro_bias = a.mean_gyro;
  if (opt.latitude) {
    const double lat = *opt.latitude;
    if (opt.yaw) {
      const Eigen::Vector3d omega_w(0.0, kOmegaEarth * std::cos(lat), kOmegaEarth * std::sin(lat));
      a.gyro_bias -= a.R_w_b.transpose() * omega_w;
    } else {
      a.gyro_bias -= kOmegaEarth * std::sin(lat) * (f / a.accel_norm);  // vertical part only
      a.earth_rate_residual_bound = kOmegaEarth * std::abs(std::cos(lat));
    }
  } else {
    a.earth_rate_residual_bound = kOmegaEarth;
  }
  return a;
}

std::vector<StationaryInterval> detectStationary(const ImuSamples& s, const StationarityOptions& opt) {
  std::vector<StationaryInterval> out;
  if (s.size() < 3) return out;
  const Prefix pre(s);
  const auto half = static_cast<int64_t>(0.5 * opt.window_s * 1e9);
  std::vector<bool> still(s.size(), false);
  std::size_t lo = 0, hi = 0;  // window [lo, hi) around sample k
  for (std::size_t k = 0; k < s.size(); ++k) {
    while (s[lo].stamp_ns < s[k].stamp_ns - half) ++lo;
    while (hi < s.size() && s[hi].stamp_ns <= s[k].stamp_ns + half) ++hi;
    if (hi - lo < 3) continue;
    Eigen::Matrix<double, 6, 1> mean, sd;
    pre.stats(lo, hi, mean, sd);
    still[k] = sd.head<3>().maxCoeff() < opt.gyro_std_max && sd.tail<3>().maxCoeff() < opt.accel_std_max &&
               mean.head<3>().norm() < opt.gyro_mean_max &&
               std::abs(mean.tail<3>().norm() - opt.gravity) < opt.gravity_tolerance;
  }
  for (std::size_t k = 0; k < s.size();) {
    if (!still[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < s.size() && still[e]) ++e;
    if (static_cast<double>(s[e - 1].stamp_ns - s[k].stamp_ns) * 1e-9 >= opt.min_duration_s)
      out.push_back({k, e, s[k].stamp_ns, s[e - 1].stamp_ns});
    k = e;
  }
  return out;
}

}  // namespace canyon::imu
