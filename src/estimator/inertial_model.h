#pragma once
// The IMU side of the tightly coupled RTK/INS window (rtk-ins): frames, state propagation, the
// preintegration factor between consecutive window states, and the initial alignment.
//
// Frames: e = ECEF; w = local ENU at the origin o_e (the first inertial position), Earth-fixed
// (imu/earth_model.h); b = IMU body (the simulator's x forward, y left, z up). A window state holds
//   p_e, v_e  IMU (body origin) position and velocity in ECEF    p_w = R_w_e (p_e - o_e), v_w = R_w_e v_e
//   q_w_b     attitude body -> w                                  (EigenQuaternionManifold)
//   b         [b_g, b_a]: measured = true + bias
// and the antenna is at p_ant = p_e + R_e_w R_w_b l_b (lever arm l_b from calib.yaml).
//
// Between states i and j the IMU samples are preintegrated at b_i (imu/preintegration.h) and
// give an EcefImuFactor (ecef_imu_factor.h); gravity is evaluated at the middle of the predicted
// interval, the Earth rate is included. Its 6 bias rows are the bias random walk: no separate
// BiasRandomWalkFactor is added for such a pair.
//
// Alignment:
//  - static (the last second of IMU data stationary, imu/static_alignment.h): gyro bias (with the
//    vertical Earth rate removed) and roll/pitch, remembered for the in-motion start;
//  - in motion (GNSS speed above init_speed_mps), after a stationary interval that ended at most
//    anchor_max_age_s ago: roll, pitch and gyro bias from that interval (alignStatic over its last
//    30 s), carried to now by the gyros (imu::propagate), then turned about the vertical until the
//    body x axis points along the GNSS velocity (no side slip: a wheeled vehicle). The tilt of a
//    few seconds of gyro integration is good to a tenth of a degree, where the tilt from GNSS
//    accelerations in a canyon is degrees off (NLOS Doppler), and a wrong tilt is a wrong
//    horizontal acceleration that the window then books on the accelerometer bias;
//  - in motion without such an interval: TRIAD of two vector pairs, the specific force
//    f_b (mean over the last interval) against a_w - g_w (a_w from the GNSS velocity change), and
//    the body x axis against the GNSS velocity direction.
//    The first inertial state gets a prior: tilt init_tilt_sigma, yaw init_yaw_sigma (in the
//    quaternion tangent, i.e. half-angles about w's axes), biases as known.
#include <memory>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/cost_function.h>

#include "estimator/gnss_window.h"
#include "imu/earth_model.h"
#include "imu/imu_sample.h"
#include "imu/mechanization.h"
#include "imu/static_alignment.h"

namespace canyon::estimator {

struct InertialOptions {
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();  ///< antenna in the body frame, m
  imu::ImuNoise noise;
  double init_speed_mps = 3.0;         ///< heading from the GNSS velocity above this speed
  double init_tilt_sigma_deg = 3.0;    ///< prior of the first inertial state, roll and pitch
  double anchor_max_age_s = 120.0;     ///< a stationary interval ending this recently anchors the tilt
  double anchor_tilt_sigma_deg = 0.5;  ///< prior of roll and pitch carried from that interval
  double init_yaw_sigma_deg = 10.0;    ///< prior, yaw
  double init_gyro_bias_sigma = 5e-3;  ///< rad/s, without a static alignment
  double init_static_gyro_bias_sigma = 5e-4;  ///< rad/s, after a static alignment
  double init_accel_bias_sigma = 0.2;  ///< m/s^2
  double max_accel_bias = 1.0;         ///< m/s^2: larger estimates mean divergence (reset)
  double max_gyro_bias = 0.05;         ///< rad/s
  bool zupt = true;                    ///< zero-velocity updates when the IMU is stationary
  double zupt_sigma_mps = 0.02;        ///< sigma of the zero-velocity factor
  double zupt_max_speed_mps = 0.5;     ///< no zero-velocity update above this predicted speed
  /// A standstill that anchors the tilt and the gyro bias must be confirmed by the GNSS speed:
  /// the IMU alone cannot tell standing from a constant acceleration (a 1.2 m/s^2 braking before
  /// a corner changes |f| by only 0.07 m/s^2 and tilts the "level" by 7 deg).
  double standstill_max_speed_mps = 0.2;
  /// Non-holonomic constraint of a wheeled vehicle at every state (motion_factors.h): no velocity
  /// along the body y and z axes. Off by default: it helps in the tunnel and is noise in the
  /// canyon (docs/rtk_ins.md, "Session 7").
  bool nhc = false;
  double nhc_sigma_lateral_mps = 0.1;   ///< sigma of the body-y velocity
  double nhc_sigma_vertical_mps = 0.1;  ///< sigma of the body-z velocity
};

/// What the first inertial state starts from.
struct InertialInit {
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
  imu::ImuBias bias;
  double gyro_bias_sigma = 0.0;
  double tilt_sigma_deg = 0.0;  ///< prior on roll and pitch; 0: InertialOptions::init_tilt_sigma_deg
};

class InertialModel {
 public:
  /// `samples` must outlive the model (the pipeline owns them), sorted by time.
  InertialModel(InertialOptions opt, const imu::ImuSamples& samples);

  const InertialOptions& options() const { return opt_; }
  bool hasFrame() const { return frame_ != nullptr; }
  void setOrigin(const Eigen::Vector3d& origin_e);
  const imu::LocalLevelFrame& frame() const { return *frame_; }
  Eigen::Matrix3d R_e_w() const { return frame_->R_w_e().transpose(); }

  imu::NavState navState(const EpochState& s) const;     ///< IMU state in w
  void setNavState(const imu::NavState& n, EpochState& s) const;
  static imu::ImuBias bias(const EpochState& s);

  /// Mechanizes `prev` to time t into `next` (p, v, q; b copied). False if the IMU does not cover it.
  bool predict(const EpochState& prev, GpsTime t, EpochState& next) const;
  /// The preintegration factor between i and j (j's current values pick gravity); nullptr if the
  /// IMU does not cover [t_i, t_j].
  ceres::CostFunction* imuFactor(const EpochState& i, const EpochState& j) const;
  /// R_e_w R_w_b l_b of a state.
  Eigen::Vector3d leverArmEcef(const EpochState& s) const;
  Eigen::Vector3d antennaPosition(const EpochState& s) const { return Eigen::Map<const Eigen::Vector3d>(s.p) + leverArmEcef(s); }
  /// The lever arm in ECEF before any attitude is estimated (rtk-ins before its alignment): the
  /// up axis in b is the mean specific force of the second before t (gravity; a vehicle's own
  /// accelerations tilt it by a/g), the heading is unknown. Returns R_e_w (l_b . up_b) e_up and
  /// sets *h_var_m2 to the variance of each horizontal axis for the horizontal part of l_b,
  /// |l_h|^2 / 2 for a direction spread over the circle. nullopt without IMU data at t.
  std::optional<Eigen::Vector3d> levelLeverArmEcef(GpsTime t, double* h_var_m2) const;
  /// Bias-corrected gyro rate w_b at t (interpolated), for the lever-arm velocity.
  Eigen::Vector3d gyroRate(const EpochState& s) const;

  /// Notes a standstill at t when the window's (GNSS) speed is below standstill_max_speed_mps and
  /// the second of IMU data before t is stationary: its gyro bias and the time are kept for
  /// initInMotion.
  void observeStatic(GpsTime t, const Eigen::Vector3d& pos_e, double speed_mps);
  /// Zero-velocity update for state s: the second of IMU data before it is stationary and its
  /// (predicted) speed is below zupt_max_speed_mps. The speed test keeps a smooth cruise, which a
  /// noise-level IMU cannot tell from standing still, out. Below standstill_max_speed_mps it also
  /// notes the standstill, as observeStatic does.
  bool zeroVelocity(const EpochState& s);
  /// In-motion alignment at t from the GNSS velocity v_e (and the previous one, dt before, if
  /// known, for the acceleration); nullopt while slower than init_speed_mps or without IMU data.
  std::optional<InertialInit> initInMotion(GpsTime t, const Eigen::Vector3d& v_e,
                                           const std::optional<Eigen::Vector3d>& v_prev_e, double dt) const;
  /// The prior on q and b of the first inertial state (a residual over {q, b}).
  ceres::CostFunction* initPrior(EpochState& s, const InertialInit& init, const ceres::Manifold* quat) const;

  /// Estimates beyond the bounds (biases), or not finite: the solution has diverged.
  bool diverged(const EpochState& s) const;

 private:
  InertialOptions opt_;
  const imu::ImuSamples& samples_;
  std::unique_ptr<imu::LocalLevelFrame> frame_;
  std::optional<Eigen::Vector3d> static_gyro_bias_;
  std::optional<int64_t> last_standstill_ns_;  ///< latest GNSS-confirmed standstill (observeStatic)
  void noteStandstill(GpsTime t, const imu::StaticAlignment& a);
  /// The static alignment of the second of IMU data before t, if that second is stationary.
  std::optional<imu::StaticAlignment> stationaryAlignment(GpsTime t, const Eigen::Vector3d& pos_e) const;
  /// The attitude at t (yaw arbitrary) and gyro bias carried from the IMU-stationary interval of the
  /// last GNSS-confirmed standstill, cut at that standstill.
  std::optional<std::pair<Eigen::Quaterniond, Eigen::Vector3d>> staticAnchor(GpsTime t) const;
};

}  // namespace canyon::estimator
