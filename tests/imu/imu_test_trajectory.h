#pragma once
// A smooth analytic trajectory in the Earth-fixed ENU frame w with exact derivatives, and the
// error-free IMU samples it produces under the module's frame convention (earth_model.h):
//   w_ib_b = w_wb_b + R_b_w Omega_w,   f_b = R_b_w (a_w - g_w(p) + 2 Omega_w x v_w)
// Attitude R_w_b = Exp(phi(t)), so w_wb_b = Jr(phi) dphi/dt.
#include <cmath>

#include <Eigen/Core>

#include "common/time.h"
#include "imu/earth_model.h"
#include "imu/imu_residual.h"
#include "imu/imu_sample.h"
#include "imu/mechanization.h"
#include "imu/so3.h"

namespace canyon::imu::test {

inline const Geodetic kOrigin{48.78 * kDeg, 9.18 * kDeg, 300.0};  // Stuttgart-like
inline constexpr int64_t kT0 = 1'372'000'000'000'000'000;           // a GPS time, ns

class TruthTrajectory {
 public:
  explicit TruthTrajectory(const LocalLevelFrame& frame = LocalLevelFrame(kOrigin), double scale = 1.0)
      : frame_(frame), k_(scale) {}

  // p(t) = k [30 sin(0.2 t) + 2 t, 20 (1 - cos(0.15 t)), 1.5 sin(0.3 t)]
  Eigen::Vector3d p(double t) const {
    return k_ * Eigen::Vector3d(30 * std::sin(0.2 * t) + 2 * t, 20 * (1 - std::cos(0.15 * t)), 1.5 * std::sin(0.3 * t));
  }
  Eigen::Vector3d v(double t) const {
    return k_ * Eigen::Vector3d(6 * std::cos(0.2 * t) + 2, 3 * std::sin(0.15 * t), 0.45 * std::cos(0.3 * t));
  }
  Eigen::Vector3d a(double t) const {
    return k_ * Eigen::Vector3d(-1.2 * std::sin(0.2 * t), 0.45 * std::cos(0.15 * t), -0.135 * std::sin(0.3 * t));
  }
  // phi(t) = [0.1 sin(0.7 t), 0.08 sin(0.5 t + 0.3), 0.3 + 0.4 t + 0.3 sin(0.2 t)] (scaled by k, plus 0.3)
  Eigen::Vector3d phi(double t) const {
    return Eigen::Vector3d(k_ * 0.1 * std::sin(0.7 * t), k_ * 0.08 * std::sin(0.5 * t + 0.3),
                           0.3 + k_ * (0.4 * t + 0.3 * std::sin(0.2 * t)));
  }
  Eigen::Vector3d phiDot(double t) const {
    return k_ * Eigen::Vector3d(0.07 * std::cos(0.7 * t), 0.04 * std::cos(0.5 * t + 0.3), 0.4 + 0.06 * std::cos(0.2 * t));
  }
  Eigen::Matrix3d R(double t) const { return expSO3(phi(t)); }

  ImuSample ideal(int64_t stamp_ns) const {
    const double t = seconds(stamp_ns);
    const Eigen::Matrix3d Rt = R(t).transpose();
    const Eigen::Vector3d& W = frame_.omegaIe();
    ImuSample s;
    s.stamp_ns = stamp_ns;
    s.gyro_b = rightJacobianSO3(phi(t)) * phiDot(t) + Rt * W;
    s.accel_b = Rt * (a(t) - frame_.gravity(p(t)) + 2.0 * W.cross(v(t)));
    return s;
  }
  ImuSamples samples(int64_t t0_ns, int64_t t1_ns, int64_t step_ns, const ImuBias& bias = {}) const {
    ImuSamples out;
    for (int64_t t = t0_ns; t <= t1_ns; t += step_ns) {
      ImuSample s = ideal(t);
      s.gyro_b += bias.gyro;
      s.accel_b += bias.accel;
      out.push_back(s);
    }
    return out;
  }
  ImuState state(int64_t stamp_ns, const ImuBias& bias = {}) const {
    const double t = seconds(stamp_ns);
    return {R(t), p(t), v(t), bias};
  }
  NavState nav(int64_t stamp_ns) const {
    const double t = seconds(stamp_ns);
    return {stamp_ns, Eigen::Quaterniond(R(t)), p(t), v(t)};
  }
  const LocalLevelFrame& frame() const { return frame_; }
  static double seconds(int64_t stamp_ns) { return static_cast<double>(stamp_ns - kT0) * 1e-9; }

 private:
  LocalLevelFrame frame_;
  double k_;
};

}  // namespace canyon::imu::test
