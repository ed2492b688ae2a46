#include "sim/reference_integrator.h"

namespace canyon::sim {
namespace {

Eigen::Quaterniond toQuat(const Eigen::Vector4d& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

}  // namespace

ReferenceIntegrator::Deriv ReferenceIntegrator::deriv(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                                      const Eigen::Vector4d& q4, const Eigen::Vector3d& w_ib,
                                                      const Eigen::Vector3d& f) const {
  const Eigen::Quaterniond q = toQuat(q4).normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d& omega = frame_.omegaIe();
  const Eigen::Vector3d w_wb = w_ib - R.transpose() * omega;
  // dq/dt = 1/2 q (x) (0, w_wb)
  const Eigen::Quaterniond dq = toQuat(q4) * Eigen::Quaterniond(0.0, w_wb.x(), w_wb.y(), w_wb.z());
  Deriv d;
  d.dp = v;
  d.dv = R * f + frame_.gravity(p) - 2.0 * omega.cross(v);
  d.dq = 0.5 * Eigen::Vector4d(dq.w(), dq.x(), dq.y(), dq.z());
  return d;
}

void ReferenceIntegrator::step(const ImuSample& a, const ImuSample& b, double dt) {
  const Eigen::Vector3d wm = 0.5 * (a.gyro_b + b.gyro_b), fm = 0.5 * (a.accel_b + b.accel_b);
  const Eigen::Vector4d q0(x_.q_w_b.w(), x_.q_w_b.x(), x_.q_w_b.y(), x_.q_w_b.z());
  const Deriv k1 = deriv(x_.p_w, x_.v_w, q0, a.gyro_b, a.accel_b);
  const Deriv k2 = deriv(x_.p_w + 0.5 * dt * k1.dp, x_.v_w + 0.5 * dt * k1.dv, q0 + 0.5 * dt * k1.dq, wm, fm);
  const Deriv k3 = deriv(x_.p_w + 0.5 * dt * k2.dp, x_.v_w + 0.5 * dt * k2.dv, q0 + 0.5 * dt * k2.dq, wm, fm);
  const Deriv k4 = deriv(x_.p_w + dt * k3.dp, x_.v_w + dt * k3.dv, q0 + dt * k3.dq, b.gyro_b, b.accel_b);
  x_.p_w += dt / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  x_.v_w += dt / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  const Eigen::Vector4d q1 = q0 + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
  x_.q_w_b = toQuat(q1).normalized();
}

}  // namespace canyon::sim
