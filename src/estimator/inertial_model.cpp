#include "estimator/inertial_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/geodesy.h"
#include "estimator/ecef_imu_factor.h"
#include "estimator/marginalization.h"
#include "imu/preintegration.h"
#include "imu/static_alignment.h"

namespace canyon::estimator {
namespace {

// Mean specific force and rate over the samples in [t0, t1]; false if there are none.
bool meanImu(const imu::ImuSamples& s, int64_t t0, int64_t t1, Eigen::Vector3d& f, Eigen::Vector3d& w) {
  auto lo = std::lower_bound(s.begin(), s.end(), t0, [](const imu::ImuSample& x, int64_t t) { return x.stamp_ns < t; });
  f.setZero();
  w.setZero();
  int n = 0;
  for (auto it = lo; it != s.end() && it->stamp_ns <= t1; ++it, ++n) {
    f += it->accel_b;
    w += it->gyro_b;
  }
  if (n == 0) return false;
  f /= n;
  w /= n;
  return true;
}

// The rotation R with R a_k = b_k for the primary pair (exact) and the secondary pair (best).
Eigen::Matrix3d triad(const Eigen::Vector3d& a1, const Eigen::Vector3d& a2, const Eigen::Vector3d& b1,
                      const Eigen::Vector3d& b2) {
  auto frame = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    Eigen::Matrix3d m;
    m.col(0) = x.normalized();
    m.col(1) = x.cross(y).normalized();
    m.col(2) = m.col(0).cross(m.col(1));
    return m;
  };
  return frame(b1, b2) * frame(a1, a2).transpose();
}

}  // namespace

InertialModel::InertialModel(InertialOptions opt, const imu::ImuSamples& samples)
    : opt_(std::move(opt)), samples_(samples) {}

void InertialModel::setOrigin(const Eigen::Vector3d& origin_e) {
  frame_ = std::make_unique<imu::LocalLevelFrame>(ecefToGeodetic(origin_e));
}

imu::NavState InertialModel::navState(const EpochState& s) const {
  imu::NavState n;
  n.stamp_ns = s.time.ns;
  n.q_w_b = Eigen::Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized();
  n.p_w = frame_->fromEcef(Eigen::Map<const Eigen::Vector3d>(s.p));
  n.v_w = frame_->R_w_e() * Eigen::Map<const Eigen::Vector3d>(s.v);
  return n;
}

void InertialModel::setNavState(const imu::NavState& n, EpochState& s) const {
  Eigen::Map<Eigen::Vector3d>(s.p) = frame_->toEcef(n.p_w);
  Eigen::Map<Eigen::Vector3d>(s.v) = R_e_w() * n.v_w;
  Eigen::Map<Eigen::Quaterniond>(s.q) = n.q_w_b.normalized();
}

imu::ImuBias InertialModel::bias(const EpochState& s) {
  imu::ImuBias b;
  b.gyro = Eigen::Map<const Eigen::Vector3d>(s.b);
  b.accel = Eigen::Map<const Eigen::Vector3d>(s.b + 3);
  return b;
}

bool InertialModel::predict(const EpochState& prev, GpsTime t, EpochState& next) const {
  imu::NavState out;
  if (!imu::propagate(*frame_, navState(prev), bias(prev), samples_, t.ns, out)) return false;
  setNavState(out, next);
  std::copy(prev.b, prev.b + 6, next.b);
  std::copy(prev.d, prev.d + 1, next.d);
  return true;
}

ceres::CostFunction* InertialModel::imuFactor(const EpochState& i, const EpochState& j) const {
  const imu::ImuSamples s = imu::sliceImu(samples_, i.time.ns, j.time.ns);
  if (s.size() < 2) return nullptr;
  auto pre = std::make_shared<imu::Preintegration>(bias(i), opt_.noise);
  pre->integrate(s);
  imu::ImuEarth earth;
  const Eigen::Vector3d mid_e = 0.5 * (Eigen::Map<const Eigen::Vector3d>(i.p) + Eigen::Map<const Eigen::Vector3d>(j.p));
  earth.gravity_w = frame_->gravity(frame_->fromEcef(mid_e));
  earth.omega_ie_w = frame_->omegaIe();
  return new EcefImuFactor(std::move(pre), earth, frame_->originEcef(), frame_->R_w_e());
}

Eigen::Vector3d InertialModel::leverArmEcef(const EpochState& s) const {
  const Eigen::Quaterniond q(s.q[3], s.q[0], s.q[1], s.q[2]);
  return R_e_w() * (q.normalized() * opt_.lever_arm_b);
}

Eigen::Vector3d InertialModel::gyroRate(const EpochState& s) const {
  const imu::ImuSamples x = imu::sliceImu(samples_, s.time.ns - 1, s.time.ns);
  if (x.empty()) return Eigen::Vector3d::Zero();
  return x.back().gyro_b - Eigen::Map<const Eigen::Vector3d>(s.b);
}

std::optional<imu::StaticAlignment> InertialModel::stationaryAlignment(GpsTime t, const Eigen::Vector3d& pos_e) const {
  auto byStamp = [](const imu::ImuSample& x, int64_t ts) { return x.stamp_ns < ts; };
  const auto lo = std::lower_bound(samples_.begin(), samples_.end(), t.ns - 1'000'000'000, byStamp);
  const auto hi = std::lower_bound(lo, samples_.end(), t.ns + 1, byStamp);
  if (hi - lo < 20 || lo == samples_.begin()) return std::nullopt;
  imu::AlignmentOptions ao;
  ao.latitude = ecefToGeodetic(pos_e).lat;
  const auto a = imu::alignStatic(samples_, static_cast<std::size_t>(lo - samples_.begin()),
                                  static_cast<std::size_t>(hi - samples_.begin()), ao);
  const imu::StationarityOptions so;
  if (!a || a->gyro_std.maxCoeff() > so.gyro_std_max || a->accel_std.maxCoeff() > so.accel_std_max ||
      a->mean_gyro.norm() > so.gyro_mean_max || std::abs(a->accel_norm - so.gravity) > so.gravity_tolerance)
    return std::nullopt;
  return a;
}

std::optional<Eigen::Vector3d> InertialModel::levelLeverArmEcef(GpsTime t, double* h_var_m2) const {
  Eigen::Vector3d f, w;
  if (!frame_ || !meanImu(samples_, t.ns - 1'000'000'000, t.ns, f, w) || !(f.norm() > 0.0)) return std::nullopt;
  const double l_up = opt_.lever_arm_b.dot(f.normalized());
  if (h_var_m2) *h_var_m2 = std::max(0.0, opt_.lever_arm_b.squaredNorm() - l_up * l_up) / 2.0;
  return R_e_w() * Eigen::Vector3d(0.0, 0.0, l_up);
}

void InertialModel::observeStatic(GpsTime t, const Eigen::Vector3d& pos_e, double speed_mps) {
  if (!(speed_mps <= opt_.standstill_max_speed_mps)) return;
  if (const auto a = stationaryAlignment(t, pos_e)) noteStandstill(t, *a);
}

void InertialModel::noteStandstill(GpsTime t, const imu::StaticAlignment& a) {
  static_gyro_bias_ = a.gyro_bias;
  last_standstill_ns_ = t.ns;
}

bool InertialModel::zeroVelocity(const EpochState& s) {
  const double speed = Eigen::Map<const Eigen::Vector3d>(s.v).norm();
  if (!opt_.zupt || speed > opt_.zupt_max_speed_mps) return false;
  const auto a = stationaryAlignment(s.time, Eigen::Map<const Eigen::Vector3d>(s.p));
  if (a && speed <= opt_.standstill_max_speed_mps) noteStandstill(s.time, *a);
  return a.has_value();
}

std::optional<std::pair<Eigen::Quaterniond, Eigen::Vector3d>> InertialModel::staticAnchor(GpsTime t) const {
  if (opt_.anchor_max_age_s <= 0.0 || samples_.empty() || !last_standstill_ns_) return std::nullopt;
  const int64_t t0 = std::max(samples_.front().stamp_ns, t.ns - static_cast<int64_t>(opt_.anchor_max_age_s * 1e9));
  if (*last_standstill_ns_ < t0) return std::nullopt;
  const imu::ImuSamples recent = imu::sliceImu(samples_, t0, t.ns);
  // The IMU-stationary interval around the confirmed standstill, up to that standstill only: the
  // same interval may run on into a constant acceleration that the IMU cannot tell apart.
  const std::vector<imu::StationaryInterval> still = imu::detectStationary(recent);
  const auto it = std::find_if(still.rbegin(), still.rend(), [&](const imu::StationaryInterval& x) {
    return x.start_ns <= *last_standstill_ns_ && *last_standstill_ns_ <= x.end_ns + 500'000'000LL;
  });
  if (it == still.rend()) return std::nullopt;
  auto byStamp = [](const imu::ImuSample& x, int64_t ts) { return x.stamp_ns < ts; };
  const auto stop = std::min(recent.begin() + static_cast<std::ptrdiff_t>(it->end),
                             std::upper_bound(recent.begin(), recent.end(), *last_standstill_ns_,
                                              [](int64_t ts, const imu::ImuSample& x) { return ts < x.stamp_ns; }));
  // Its last 30 s at most: enough to average the gyro noise, short enough for the bias to hold.
  const auto first = std::lower_bound(recent.begin() + static_cast<std::ptrdiff_t>(it->begin), stop,
                                      (stop - 1)->stamp_ns - 30'000'000'000LL, byStamp);
  if (stop - first < 20) return std::nullopt;
  const auto begin = static_cast<std::size_t>(first - recent.begin());
  const auto end = static_cast<std::size_t>(stop - recent.begin());
  imu::AlignmentOptions ao;
  ao.latitude = frame_->origin().lat;
  const auto a = imu::alignStatic(recent, begin, end, ao);
  if (!a) return std::nullopt;
  imu::NavState n0, n1;
  n0.stamp_ns = recent[end - 1].stamp_ns;
  n0.q_w_b = Eigen::Quaterniond(a->R_w_b);
  imu::ImuBias b;
  b.gyro = a->gyro_bias;
  if (!imu::propagate(*frame_, n0, b, samples_, t.ns, n1)) return std::nullopt;
  return std::make_pair(n1.q_w_b, a->gyro_bias);
}

std::optional<InertialInit> InertialModel::initInMotion(GpsTime t, const Eigen::Vector3d& v_e,
                                                        const std::optional<Eigen::Vector3d>& v_prev_e,
                                                        double dt) const {
  if (!frame_ || v_e.norm() < opt_.init_speed_mps) return std::nullopt;
  const Eigen::Vector3d v_w = frame_->R_w_e() * v_e;
  InertialInit init;
  if (const auto anchor = staticAnchor(t)) {
    const Eigen::Vector3d x_w = anchor->first * Eigen::Vector3d::UnitX();
    const double turn = std::atan2(v_w.y(), v_w.x()) - std::atan2(x_w.y(), x_w.x());
    init.q_w_b = (Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * anchor->first).normalized();
    init.bias.gyro = anchor->second;
    init.gyro_bias_sigma = opt_.init_static_gyro_bias_sigma;
    init.tilt_sigma_deg = opt_.anchor_tilt_sigma_deg;
    return init;
  }
  const double span = v_prev_e && dt > 0.0 ? dt : 0.2;
  Eigen::Vector3d f_b, w_b;
  if (!meanImu(samples_, t.ns - static_cast<int64_t>(span * 1e9), t.ns, f_b, w_b)) return std::nullopt;
  const Eigen::Vector3d a_w = v_prev_e && dt > 0.0 ? Eigen::Vector3d(frame_->R_w_e() * (v_e - *v_prev_e) / dt)
                                                   : Eigen::Vector3d::Zero();
  const Eigen::Vector3d f_w = a_w - frame_->gravity(Eigen::Vector3d::Zero());
  init.q_w_b = Eigen::Quaterniond(triad(f_b, Eigen::Vector3d::UnitX(), f_w, v_w)).normalized();
  if (static_gyro_bias_) init.bias.gyro = *static_gyro_bias_;
  init.gyro_bias_sigma = static_gyro_bias_ ? opt_.init_static_gyro_bias_sigma : opt_.init_gyro_bias_sigma;
  init.tilt_sigma_deg = opt_.init_tilt_sigma_deg;
  return init;
}

ceres::CostFunction* InertialModel::initPrior(EpochState& s, const InertialInit& init,
                                              const ceres::Manifold* quat) const {
  // Tangent of the quaternion manifold: half the rotation vector about w's axes (E, N tilt, U yaw).
  const double tilt_deg = init.tilt_sigma_deg > 0.0 ? init.tilt_sigma_deg : opt_.init_tilt_sigma_deg;
  const double tilt = 0.5 * tilt_deg * kDeg, yaw = 0.5 * opt_.init_yaw_sigma_deg * kDeg;
  Eigen::VectorXd sigma(9);
  sigma << tilt, tilt, yaw, Eigen::Vector3d::Constant(init.gyro_bias_sigma), Eigen::Vector3d::Constant(opt_.init_accel_bias_sigma);
  std::vector<MarginalizationPrior::Block> blocks{
      {s.q, 4, 3, quat, Eigen::Map<const Eigen::VectorXd>(s.q, 4)},
      {s.b, 6, 6, nullptr, Eigen::Map<const Eigen::VectorXd>(s.b, 6)}};
  const Eigen::MatrixXd J0 = sigma.cwiseInverse().asDiagonal();
  return new MarginalizationPrior(std::move(blocks), J0, Eigen::VectorXd::Zero(9));
}

bool InertialModel::diverged(const EpochState& s) const {
  const imu::ImuBias b = bias(s);
  const bool finite = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.b).allFinite() &&
                      Eigen::Map<const Eigen::Vector4d>(s.q).allFinite() &&
                      Eigen::Map<const Eigen::Vector3d>(s.p).allFinite() && Eigen::Map<const Eigen::Vector3d>(s.v).allFinite();
  return !finite || b.accel.norm() > opt_.max_accel_bias || b.gyro.norm() > opt_.max_gyro_bias;
}

}  // namespace canyon::estimator
