#pragma once
// Strapdown inertial mechanization in the Earth-fixed local-level frame w (ENU at a fixed
// origin, earth_model.h), for propagation between estimator states and IMU-rate output.
//
// Continuous model (w turns with the Earth at the constant rate Omega = omega_ie_w):
//   dR_w_b/dt = R_w_b [w_ib_b - b_g]x - [Omega]x R_w_b
//   dv_w/dt   = R_w_b (f_b - b_a) + g_w(p) - 2 Omega x v_w        (Coriolis; centrifugal is in g)
//   dp_w/dt   = v_w
// Discrete step from sample a to sample b (dt = t_b - t_a), second order (trapezoidal):
//   R_b = Exp(-Omega dt) R_a Exp(w_mid dt),  w_mid = (w_a + w_b) / 2 - b_g
//         (exact for a rate that is constant over the step: Omega is constant in w)
//   acc = (R_a (f_a - b_a) + R_b (f_b - b_a)) / 2 + g_w(p_mid) - 2 Omega x v_mid,
//         p_mid = p_a + v_a dt / 2, v_mid = v_a + (R_a (f_a - b_a) + g_w(p_a) - 2 Omega x v_a) dt / 2
//   v_b = v_a + acc dt,   p_b = p_a + (v_a + v_b) dt / 2
// The trapezoid of the specific force in w (not R_a f_mid) keeps the rotation within a step
// from biasing the velocity (an Euler step errs by ~ w f dt / 2 per second of integration).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imu/earth_model.h"
#include "imu/imu_sample.h"

namespace canyon::imu {

/// Navigation state in w: attitude R_w_b (body to world), position and velocity of the IMU.
struct NavState {
  int64_t stamp_ns = 0;                                   ///< GPS time
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();          ///< m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();          ///< m/s
};

class Strapdown {
 public:
  /// earth_rotation = false drops Omega (a flat, non-rotating Earth with gravity only).
  Strapdown(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias = {},
            bool earth_rotation = true);

  /// Advances the state from a.stamp_ns (which must equal the current stamp) to b.stamp_ns.
  void step(const ImuSample& a, const ImuSample& b);

  const NavState& state() const { return x_; }
  void setBias(const ImuBias& b) { bias_ = b; }

 private:
  LocalLevelFrame frame_;
  NavState x_;
  ImuBias bias_;
  Eigen::Vector3d omega_;
};

/// The state at every sample from samples.front() on (IMU-rate output); initial.stamp_ns must
/// equal samples.front().stamp_ns.
std::vector<NavState> mechanize(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias,
                                const ImuSamples& samples, bool earth_rotation = true);

/// The state at t_ns, propagated from `initial` over the samples that cover [initial, t_ns]
/// (end samples interpolated). Returns false if the samples do not cover the interval.
bool propagate(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias, const ImuSamples& samples,
               int64_t t_ns, NavState& out);

}  // namespace canyon::imu
