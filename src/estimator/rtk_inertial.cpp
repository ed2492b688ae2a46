// The inertial side of RtkEstimator (rtk-ins): new states and their motion factors, the antenna
// mapping of the GNSS factors, IMU-only epochs and the divergence reset. Frames and equations:
// inertial_model.h (states, alignment), ecef_imu_factor.h (IMU factor), body_offset_factor.h
// (lever arm). Without enableInertial every function here reduces to the RTK window.
//
// Motion factors between consecutive states i -> j:
//   both inertial:        EcefImuFactor (IMU preintegration, its bias rows are the random walk)
//                         and ClockDriftFactor; no constant-velocity factor; ZeroVelocityFactor on
//                         j when the IMU and the prediction say it stands still; NonHolonomicFactor
//                         on j with ins.nhc (also on the first inertial state);
//   j the first inertial: none but ClockDriftFactor; j gets the alignment prior on q, b and is
//                         tied to the earlier (antenna) states through the shared ambiguities;
//   neither inertial:     ConstantVelocityFactor and ClockDriftFactor (rtk).
#include <algorithm>
#include <limits>

#include "estimator/body_offset_factor.h"
#include "estimator/motion_factors.h"
#include "estimator/rtk_estimator.h"

namespace canyon::estimator {

void RtkEstimator::enableInertial(const InertialOptions& opt, const imu::ImuSamples& samples) {
  ins_ = std::make_unique<InertialModel>(opt, samples);
  if (opt_.inertial_cn0_slope_db > 0.0) {
    opt_.stochastic.cn0_slope_db = opt_.inertial_cn0_slope_db;
    cmp_ = gnss::CmpTracker(opt_.stochastic);
  }
}

void RtkEstimator::resetWindow() {
  information_fresh_ = false;
  window_.reset();
  arcs_.clear();
  last_gf_.clear();
  bias_monitor_.clear();
}

std::optional<EpochState> RtkEstimator::predictState(const EpochState& prev, GpsTime t) const {
  if (!ins_ || !prev.inertial) return std::nullopt;
  EpochState x;
  x.time = t;
  x.inertial = true;
  if (!ins_->predict(prev, t, x)) return std::nullopt;
  return x;
}

Eigen::Vector3d RtkEstimator::antenna(const EpochState& s) const {
  return s.inertial ? ins_->antennaPosition(s) : Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(s.p));
}

Eigen::Vector3d RtkEstimator::antennaVelocity(const EpochState& s) const {
  const Eigen::Vector3d v = Eigen::Map<const Eigen::Vector3d>(s.v);
  if (!s.inertial) return v;
  const Eigen::Quaterniond q(s.q[3], s.q[0], s.q[1], s.q[2]);
  return v + ins_->R_e_w() * (q.normalized() * ins_->gyroRate(s).cross(ins_->options().lever_arm_b));
}

std::vector<double*> RtkEstimator::antennaBlocks(EpochState& s, double* x) const {
  if (!s.inertial) return {x};
  return {x, s.q};
}

ceres::CostFunction* RtkEstimator::atAntenna(ceres::CostFunction* f, const EpochState& s, bool velocity) const {
  if (!s.inertial) return f;
  const Eigen::Vector3d& l = ins_->options().lever_arm_b;
  return new BodyOffsetFactor(f, velocity ? Eigen::Vector3d(ins_->gyroRate(s).cross(l)) : l, ins_->R_e_w());
}

EpochState* RtkEstimator::startInertial(GpsTime t, EpochState* prev, double dt, const Eigen::Vector3d& p0,
                                        const std::optional<Eigen::Vector3d>& apriori_vel) {
  if (!ins_->hasFrame()) ins_->setOrigin(p0);
  // The window's speed (Doppler) confirms a standstill the IMU reports; the SPP velocity stands in
  // before the window has a state.
  const double speed = prev ? Eigen::Map<const Eigen::Vector3d>(prev->v).norm()
                            : (apriori_vel ? apriori_vel->norm() : std::numeric_limits<double>::infinity());
  ins_->observeStatic(t, p0, speed);
  const EpochState* oldest = window_.epochs().empty() ? nullptr : window_.epochs().front().get();
  // The velocity for the alignment comes from the window when it has a state: the acceleration
  // a_w = (v_now - v_old) / span then takes both ends from one estimator. The per-epoch SPP
  // Doppler velocity carries this epoch's NLOS Doppler errors (2 (v.n)(n.u) per reflection)
  // straight into a_w, the tilt and the heading (five canyon seeds: 22.5 m -> 17.3 m mean 3D RMS).
  Eigen::Vector3d v_now = apriori_vel ? *apriori_vel : Eigen::Vector3d::Zero();
  if (prev) v_now = Eigen::Map<const Eigen::Vector3d>(prev->v);
  std::optional<Eigen::Vector3d> v_old;
  double span = 0.0;
  if (oldest && !oldest->inertial && t - oldest->time > 0.0) {
    v_old = Eigen::Map<const Eigen::Vector3d>(oldest->v);
    span = t - oldest->time;
  }
  const auto init = ins_->initInMotion(t, v_now, v_old, span);
  if (!init) return nullptr;
  EpochState& s = window_.addEpoch(t, true);
  Eigen::Map<Eigen::Quaterniond>(s.q) = init->q_w_b;
  Eigen::Map<Eigen::Vector3d>(s.b) = init->bias.gyro;
  Eigen::Map<Eigen::Vector3d>(s.b + 3) = init->bias.accel;
  Eigen::Map<Eigen::Vector3d>(s.v) = v_now;
  Eigen::Map<Eigen::Vector3d>(s.p) = p0 - ins_->leverArmEcef(s);
  window_.problem().AddResidualBlock(ins_->initPrior(s, *init, window_.quaternionManifold()), nullptr, s.q, s.b);
  if (prev) {
    s.d[0] = prev->d[0];
    window_.problem().AddResidualBlock(new ClockDriftFactor(dt, opt_.clock_drift_sigma), nullptr, prev->d, s.d);
  }
  addNonHolonomic(s);
  return &s;
}

EpochState& RtkEstimator::addState(GpsTime t, EpochState* prev, double dt, const Eigen::Vector3d& p0,
                                   const std::optional<EpochState>& predicted,
                                   const std::optional<Eigen::Vector3d>& apriori_vel) {
  if (ins_ && prev && predicted) {
    EpochState& s = window_.addEpoch(t, true);
    std::copy(predicted->p, predicted->p + 3, s.p);
    std::copy(predicted->v, predicted->v + 3, s.v);
    std::copy(predicted->q, predicted->q + 4, s.q);
    std::copy(prev->b, prev->b + 6, s.b);
    s.d[0] = prev->d[0];
    if (ceres::CostFunction* f = ins_->imuFactor(*prev, s))
      window_.problem().AddResidualBlock(f, nullptr, {prev->q, prev->p, prev->v, prev->b, s.q, s.p, s.v, s.b});
    window_.problem().AddResidualBlock(new ClockDriftFactor(dt, opt_.clock_drift_sigma), nullptr, prev->d, s.d);
    // Standing still (a stop at a crossing): without this, NLOS code drags the position while the
    // IMU factors alone let it drift at the accelerometer-bias level.
    if (ins_->zeroVelocity(s))
      window_.problem().AddResidualBlock(new ZeroVelocityFactor(ins_->options().zupt_sigma_mps), nullptr, s.v);
    addNonHolonomic(s);
    return s;
  }
  if (ins_)
    if (EpochState* s = startInertial(t, prev, dt, p0, apriori_vel)) return *s;
  EpochState& s = window_.addEpoch(t);
  Eigen::Map<Eigen::Vector3d>(s.p) = p0;
  if (prev) {
    std::copy(prev->v, prev->v + 3, s.v);
    s.d[0] = prev->d[0];
    window_.problem().AddResidualBlock(new ConstantVelocityFactor(dt, opt_.q_horizontal, opt_.q_vertical, R_enu_ecef_),
                                       nullptr, prev->p, prev->v, s.p, s.v);
    window_.problem().AddResidualBlock(new ClockDriftFactor(dt, opt_.clock_drift_sigma), nullptr, prev->d, s.d);
  } else if (apriori_vel) {
    Eigen::Map<Eigen::Vector3d>(s.v) = *apriori_vel;
  }
  return s;
}

void RtkEstimator::addNonHolonomic(EpochState& s) {
  const InertialOptions& o = ins_->options();
  if (!o.nhc) return;
  window_.problem().AddResidualBlock(
      new NonHolonomicFactor(ins_->R_e_w().transpose(), o.nhc_sigma_lateral_mps, o.nhc_sigma_vertical_mps), nullptr,
      {s.q, s.v});
}

void RtkEstimator::finishInertial(RtkEpochResult& out, EpochState& s) {
  if (ins_->diverged(s)) {
    out.valid = false;
    out.note = "inertial solution diverged: window reset";
    out.restarted = true;
    resetWindow();
    return;
  }
  if (!out.valid) {  // no GNSS factor this epoch: the state rests on the IMU
    out.valid = true;
    out.quality = 7;
    out.pos = antenna(s);
    if (const auto c = latestPositionCovariance()) out.pos_cov = *c;  // grows with the outage
  }
  out.pos -= ins_->leverArmEcef(s);  // report the body origin
  out.vel = Eigen::Map<const Eigen::Vector3d>(s.v);
  out.has_attitude = true;
  out.q_w_b = Eigen::Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized();
  window_.marginalizeOld();
}

// Before the alignment the window holds antenna states without attitude, yet rtk-ins reports the
// body origin at every epoch: the lever arm's vertical part comes off exactly, its horizontal
// part (whose direction needs the heading) widens the horizontal covariance.
void RtkEstimator::antennaToBodyOrigin(RtkEpochResult& out) const {
  double h_var = 0.0;
  const auto l_e = ins_->levelLeverArmEcef(out.time, &h_var);
  if (!l_e) return;
  out.pos -= *l_e;
  const Eigen::Matrix3d R = ins_->R_e_w();
  out.pos_cov += R * Eigen::Vector3d(h_var, h_var, 0.0).asDiagonal() * R.transpose();
}

RtkEpochResult RtkEstimator::processImuOnly(GpsTime t) {
  RtkEpochResult out;
  out.time = t;
  EpochState* prev = window_.latest();
  if (!ins_ || !prev || !prev->inertial || t - prev->time <= 0.0) return out;
  const auto predicted = predictState(*prev, t);
  if (!predicted) return out;
  EpochState& s = addState(t, prev, t - prev->time, antenna(*predicted), predicted, std::nullopt);
  solve(5);
  finishInertial(out, s);
  return out;
}

}  // namespace canyon::estimator
