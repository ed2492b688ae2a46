#include "imu/imu_residual.h"

#include "imu/so3.h"

namespace canyon::imu {

Vector15 imuResidual(const Preintegration& pre, const ImuEarth& earth, const ImuState& i, const ImuState& j,
                     ImuResidualJacobians* jac) {
  const double Dt = pre.dt(), Dt2 = Dt * Dt;
  const Eigen::Vector3d& W = earth.omega_ie_w;
  const Eigen::Vector3d& g = earth.gravity_w;
  const Eigen::Matrix3d A = expSO3(W * Dt);
  const Eigen::Matrix3d Rit = i.R_w_b.transpose();
  const Eigen::Vector3d w_i = Rit * W;
  const Eigen::Vector3d dbg = i.bias.gyro - pre.linearizationBias().gyro;

  const Eigen::Matrix3d dR = pre.deltaR(i.bias);
  const Eigen::Vector3d X_v = j.v_w - i.v_w - g * Dt + 2.0 * W.cross(j.p_w - i.p_w);
  const Eigen::Vector3d X_p =
      j.p_w - i.p_w - i.v_w * Dt - 0.5 * g * Dt2 + W.cross(2.0 * i.v_w + j.v_w) * (Dt2 / 3.0);

  Vector15 r;
  const Eigen::Matrix3d M = Rit * A * j.R_w_b;  // R_i^T A R_j
  const Eigen::Vector3d rR = logSO3(dR.transpose() * M);
  r.segment<3>(0) = rR;
  r.segment<3>(3) = Rit * X_v + w_i.cross(pre.earthMomentV()) - pre.deltaV(i.bias);
  r.segment<3>(6) = Rit * X_p + w_i.cross(pre.earthMomentP()) - pre.deltaP(i.bias);
  r.segment<3>(9) = j.bias.gyro - i.bias.gyro;
  r.segment<3>(12) = j.bias.accel - i.bias.accel;
  if (!jac) return r;

  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d JrInv = rightJacobianInvSO3(rR);
  const Eigen::Matrix3d Wx = skew(W), wix = skew(w_i);
  ImuResidualJacobians& J = *jac;
  for (Mat15x3* m : {&J.R_i, &J.p_i, &J.v_i, &J.R_j, &J.p_j, &J.v_j}) m->setZero();
  J.b_i.setZero();
  J.b_j.setZero();

  // Rotation i: R_i^T -> Exp(-d) R_i^T; w_i -> w_i + w_i x d.
  J.R_i.block<3, 3>(0, 0) = -JrInv * M.transpose();
  J.R_i.block<3, 3>(3, 0) = skew(Rit * X_v) - skew(pre.earthMomentV()) * wix;
  J.R_i.block<3, 3>(6, 0) = skew(Rit * X_p) - skew(pre.earthMomentP()) * wix;
  J.R_j.block<3, 3>(0, 0) = JrInv;

  J.v_i.block<3, 3>(3, 0) = -Rit;
  J.v_i.block<3, 3>(6, 0) = Rit * (-Dt * I3 + Wx * (2.0 * Dt2 / 3.0));
  J.v_j.block<3, 3>(3, 0) = Rit;
  J.v_j.block<3, 3>(6, 0) = Rit * Wx * (Dt2 / 3.0);

  J.p_i.block<3, 3>(3, 0) = -2.0 * Rit * Wx;
  J.p_i.block<3, 3>(6, 0) = -Rit;
  J.p_j.block<3, 3>(3, 0) = 2.0 * Rit * Wx;
  J.p_j.block<3, 3>(6, 0) = Rit;

  // Bias i: dR(b) = dR^ Exp(J_Rg db_g); the perturbation passes through Jr of that correction.
  const Eigen::Vector3d phi = pre.dR_dbg() * dbg;
  J.b_i.block<3, 3>(0, 0) = -JrInv * expSO3(-rR) * rightJacobianSO3(phi) * pre.dR_dbg();
  J.b_i.block<3, 3>(3, 0) = -pre.dV_dbg();
  J.b_i.block<3, 3>(3, 3) = -pre.dV_dba();
  J.b_i.block<3, 3>(6, 0) = -pre.dP_dbg();
  J.b_i.block<3, 3>(6, 3) = -pre.dP_dba();
  J.b_i.block<6, 6>(9, 0) = -Eigen::Matrix<double, 6, 6>::Identity();
  J.b_j.block<6, 6>(9, 0) = Eigen::Matrix<double, 6, 6>::Identity();
  return r;
}

Eigen::Matrix<double, 15, 15> imuResidualCovariance(const Preintegration& pre) {
  Eigen::Matrix<double, 15, 15> C = Eigen::Matrix<double, 15, 15>::Zero();
  C.topLeftCorner<9, 9>() = pre.covariance();
  C.bottomRightCorner<6, 6>() = pre.biasWalkCovariance();
  return C;
}

}  // namespace canyon::imu
