#pragma once
// Doppler-aided position filter for single-point positioning in urban canyons.
//
// Per-epoch SPP in a street canyon has a heavy tail: a few epochs with two or three NLOS
// pseudoranges that RAIM cannot isolate land 50-80 m off, and on the Hong Kong data the worst
// 5 % of epochs carry about 60 % of the squared horizontal error. Doppler, by contrast, is
// hardly affected by the extra path of a reflection (it biases the range, not its rate), so
// the Doppler velocity carries the position from epoch to epoch far better than SPP fixes it.
//
// State: ECEF position x with covariance P. Causal, one step per epoch k:
//   predict   x- = x + dt (v_{k-1} + v_k) / 2          (trapezoid of the Doppler velocities)
//             P- = P + dt^2 (C_{v,k-1} + C_{v,k}) / 4 + q dt I      (q: velocity model error)
//             (no velocity at either end: P- = P + (v_max dt)^2 I, i.e. nothing is known)
//   update    y = z_k - x-,  S = P- + R_k,  R_k = s2_k C_z,k     (z, C_z: the SPP fix; s2_k the
//             fit's variance factor chi2/dof, floored at 1, so an inconsistent fit counts less)
//             d2 = y' S^-1 y; if d2 > chi2_3(1 - pfa) the fix is an outlier: x = x- (coast).
//             else K = P- S^-1, x = x- + K y, P = (I - K) P-.
// After max_coast_s of rejected fixes, or when P grows beyond reset_sigma_m, the filter
// restarts from the current fix (so a wrong prediction cannot lock out good fixes for long).
// Each output keeps the fix's satellites, DOPs and clocks; only position and its covariance
// change, and `coasted` says that the fix itself was rejected.
#include <optional>

#include <Eigen/Core>

#include "gnss/spp.h"

namespace canyon::gnss {

struct SppFilterOptions {
  double velocity_noise_mps2 = 0.5;  ///< q, (m/s)^2 per s: velocity model error
  double outlier_pfa = 1e-3;         ///< innovation test false-alarm probability
  double max_coast_s = 10.0;         ///< longest run of rejected fixes before a restart
  double reset_sigma_m = 50.0;       ///< restart when sqrt(trace P) exceeds this
  double max_gap_s = 5.0;            ///< restart after a longer gap between epochs
  double max_speed_mps = 100.0;      ///< v_max of a prediction without velocity
};

struct SppFilterOutput {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();
  bool coasted = false;   ///< the fix was rejected by the innovation test
  double innovation_d2 = 0.0;
};

class SppPositionFilter {
 public:
  explicit SppPositionFilter(SppFilterOptions opt = {});
  /// Feeds one valid SPP solution (in time order); returns the filtered position.
  SppFilterOutput update(const SppSolution& fix);
  void reset() { state_.reset(); }

 private:
  struct State {
    GpsTime time;
    Eigen::Vector3d x;
    Eigen::Matrix3d P;
    std::optional<Eigen::Vector3d> vel;
    Eigen::Matrix3d vel_cov;
    double coast_s = 0.0;
  };
  SppFilterOutput restart(const SppSolution& fix, const Eigen::Matrix3d& R);

  SppFilterOptions opt_;
  double gate_;
  std::optional<State> state_;
};

}  // namespace canyon::gnss
