#pragma once
// The IMU preintegration factor (imu/imu_factor.h) on window states stored in ECEF.
//
// The window keeps each state's IMU position and velocity in ECEF (so that the GNSS factors see
// them unchanged, body_offset_factor.h adds the lever arm); the IMU model lives in the local ENU
// frame w of imu/earth_model.h, fixed at an origin o_e (the inertial model's first position):
//   p_w = R_w_e (p_e - o_e),   v_w = R_w_e v_e      (w is Earth-fixed, so velocities just rotate)
// The attitude q_w_b and the biases are stored as ImuFactor wants them.
// Parameter blocks: q_w_b,i (4, EigenQuaternionManifold), p_e,i (3), v_e,i (3), b_i (6),
//                   q_w_b,j (4), p_e,j (3), v_e,j (3), b_j (6).
// Jacobians: those of ImuFactor, the p and v columns multiplied by R_w_e (chain rule of the
// linear map above); the quaternion and bias columns are passed through.
#include <memory>

#include <Eigen/Core>
#include <ceres/sized_cost_function.h>

#include "imu/imu_factor.h"

namespace canyon::estimator {

class EcefImuFactor : public ceres::SizedCostFunction<15, 4, 3, 3, 6, 4, 3, 3, 6> {
 public:
  EcefImuFactor(std::shared_ptr<const imu::Preintegration> pre, const imu::ImuEarth& earth,
                const Eigen::Vector3d& origin_e, const Eigen::Matrix3d& R_w_e);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const imu::ImuFactor& imuFactor() const { return f_; }

 private:
  imu::ImuFactor f_;
  Eigen::Vector3d o_e_;
  Eigen::Matrix3d R_w_e_;
};

}  // namespace canyon::estimator
