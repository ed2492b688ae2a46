#pragma once
// A small reference strapdown integrator in the simulator's Earth-fixed world frame w, used to
// check that the synthesised IMU output is consistent with the truth trajectory (tests, and
// anyone who wants a dead-reckoning baseline). It integrates
//   dR_w_b/dt = R_w_b [w_ib_b - R_b_w Omega_w]x
//   dv_w/dt   = R_w_b f_b + g_w(p) - 2 Omega_w x v_w
//   dp_w/dt   = v_w
// with classical Runge-Kutta 4 between consecutive samples, the IMU signals linear in between
// (attitude as a unit quaternion, renormalised each step). Not an estimator: no biases.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/imu_synth.h"
#include "imu/earth_model.h"

namespace canyon::sim {

struct NavState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();          ///< m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();          ///< m/s
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
};

class ReferenceIntegrator {
 public:
  ReferenceIntegrator(const imu::LocalLevelFrame& frame, const NavState& start) : frame_(frame), x_(start) {}

  /// Advances by dt_s from sample a to sample b (a at the current time, b at the end).
  void step(const ImuSample& a, const ImuSample& b, double dt_s);
  const NavState& state() const { return x_; }

 private:
  struct Deriv {
    Eigen::Vector3d dp, dv;
    Eigen::Vector4d dq;  // w x y z
  };
  Deriv deriv(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector4d& q, const Eigen::Vector3d& w,
              const Eigen::Vector3d& f) const;

  imu::LocalLevelFrame frame_;
  NavState x_;
};

}  // namespace canyon::sim
