#include "gnss/spp_filter.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "common/statistics.h"

namespace canyon::gnss {
namespace {

// Measurement covariance of a fix: its formal covariance scaled by the fit's variance factor
// (chi2 / dof, never below 1). A fit with dof 0 has no such check and keeps its formal value.
Eigen::Matrix3d fixCovariance(const SppSolution& fix) {
  const double s2 = fix.dof >= 1 ? std::max(1.0, fix.chi2 / fix.dof) : 1.0;
  return s2 * fix.pos_cov;
}

}  // namespace

SppPositionFilter::SppPositionFilter(SppFilterOptions opt)
    : opt_(opt), gate_(chiSquareQuantile(1.0 - opt.outlier_pfa, 3)) {}

SppFilterOutput SppPositionFilter::restart(const SppSolution& fix, const Eigen::Matrix3d& R) {
  State s;
  s.time = fix.time;
  s.x = fix.pos;
  s.P = R;
  if (fix.has_velocity) s.vel = fix.vel;
  s.vel_cov = fix.vel_cov;
  state_ = s;
  return SppFilterOutput{fix.pos, R, false, 0.0};
}

SppFilterOutput SppPositionFilter::update(const SppSolution& fix) {
  const Eigen::Matrix3d R = fixCovariance(fix);
  if (!state_) return restart(fix, R);
  State& s = *state_;
  const double dt = fix.time - s.time;
  if (dt <= 0.0 || dt > opt_.max_gap_s) return restart(fix, R);

  // Predict with the trapezoid of the two Doppler velocities (or whichever exists).
  Eigen::Vector3d x = s.x;
  Eigen::Matrix3d P = s.P;
  const bool v0 = s.vel.has_value(), v1 = fix.has_velocity;
  if (v0 && v1) {
    x += 0.5 * dt * (*s.vel + fix.vel);
    P += 0.25 * dt * dt * (s.vel_cov + fix.vel_cov);
  } else if (v0 || v1) {
    x += dt * (v0 ? *s.vel : fix.vel);
    P += dt * dt * (v0 ? s.vel_cov : fix.vel_cov);
  } else {
    P += std::pow(opt_.max_speed_mps * dt, 2) * Eigen::Matrix3d::Identity();
  }
  P += opt_.velocity_noise_mps2 * dt * Eigen::Matrix3d::Identity();

  const Eigen::Vector3d y = fix.pos - x;
  const Eigen::Matrix3d S = P + R;
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt(S);
  const double d2 = y.dot(S_ldlt.solve(y));
  SppFilterOutput out;
  out.innovation_d2 = d2;
  if (!(d2 <= gate_)) {
    s.coast_s += dt;
    if (s.coast_s > opt_.max_coast_s || std::sqrt(P.trace()) > opt_.reset_sigma_m)
      return restart(fix, R);
    out.coasted = true;
  } else {
    const Eigen::Matrix3d K = S_ldlt.solve(P).transpose();  // P S^-1 (P, S symmetric)
    x += K * y;
    P = (Eigen::Matrix3d::Identity() - K) * P;
    P = 0.5 * (P + P.transpose());
    s.coast_s = 0.0;
  }
  s.time = fix.time;
  s.x = x;
  s.P = P;
  s.vel = fix.has_velocity ? std::optional<Eigen::Vector3d>(fix.vel) : std::nullopt;
  s.vel_cov = fix.vel_cov;
  out.pos = x;
  out.pos_cov = P;
  return out;
}

}  // namespace canyon::gnss
