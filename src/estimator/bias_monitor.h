#pragma once
// A check of the window's absolute position that does not come from the window: the consensus of
// the code over the last seconds, taken at the positions the window solved.
//
// Why: in a street canyon the window can be metres off and sure of it (wrong fixes held, NLOS
// code taken in earlier). Its residual test then rejects the LOS code that would correct it, one
// epoch at a time (docs/rtk_ins.md, "Session 12": seed 61 rejected the LOS G17 741 times while
// 6-12 m off). Each epoch alone is too weak to tell; seconds of epochs agreeing on one offset are
// not.
//
// Signals. Per epoch k and group g (system, band), with p_k the window's antenna position (ECEF)
// after its solve, each code signal i gives the SD innovation
//     e_i = SD_i - (rho_i(p_k) - rho_base,i)        (m; the troposphere is already removed)
// with u_i the unit vector to the satellite and sigma_i its SD code sigma (C/N0 weighting and the
// SPP screen included). If the true antenna is at p_k + delta (one delta over the buffer: the
// window's relative motion is good to centimetres), then, since rho(p + delta) = rho(p) - u^T delta,
//     x_i(delta) = e_i + u_i^T delta = c_gk + noise (+ NLOS delay),
// c_gk the group's receiver clock at that epoch. Every code signal enters, the ones the window
// rejected or gated too; signals known to be reflections (Doppler gate, SPP exclusion) do not.
//
// Estimate. delta minimizes the truncated quadratic
//     C(delta) = sum_gk sum_i min((x_i - c_gk)^2 / sigma_i^2, c^2),  c_gk = weighted median of x_i
// (weights 1 / sigma_i^2: the clock of the LOS majority, not of a delayed reference). Hypotheses:
// delta = 0 (the window as it is), the previous check's delta, and random triplets of double
// differences (signal against its group's least-sigma signal) from the better half of the
// signals (RANSAC); the best is refined by least squares over its inliers with the clocks
// eliminated, whose normal matrix N gives delta's covariance. NLOS signals disagree with each
// other, so they stay outliers of every hypothesis; LOS signals agree on the window's true offset.
// The window is called off when C(0) - C(delta) exceeds a margin, |delta| lies between a floor
// and a bound, and delta's largest sigma stays below a limit. N^-1 is scaled for the buffer's
// correlated epochs (decorrelation_m).
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/time.h"
#include "gnss/single_difference.h"

namespace canyon::estimator {

struct BiasMonitorOptions {
  double span_s = 5.0;         ///< seconds of epochs in the consensus
  double truncation = 3.0;     ///< c: a signal beyond c sigma costs c^2
  double min_offset_m = 2.0;   ///< a smaller delta is not acted on
  double min_gain = 800.0;     ///< C(0) - C(delta) needed, in units of squared sigma
  int hypotheses = 300;        ///< random triplets per check
  /// Consecutive epochs are not independent draws: NLOS delays and multipath change with the
  /// antenna's position, not with time (at a standstill they stay). N^-1 is scaled so that the
  /// buffer counts as one independent epoch per this many metres between its ends (at least one).
  double decorrelation_m = 2.0;
  double max_sigma_m = 0.5;    ///< largest sigma of delta (any direction) that is acted on
  /// A larger consensus is not acted on. A wall reflects NLOS signals as if they came to the
  /// antenna's mirror image, so reflections off one wall agree on an offset twice the wall's distance.
  double max_offset_m = 15.0;
  double interval_s = 1.0;     ///< seconds between checks
};

struct BiasSignal {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< unit vector to the satellite, ECEF
  double e = 0.0;              ///< SD code innovation at the window's antenna, m
  double sigma = 1.0;          ///< SD code sigma, m
  int sat = 0;                 ///< an id of the satellite, for the triplets
};

struct BiasGroup {  ///< one system and band at one epoch: one receiver clock
  double t = 0.0;              ///< seconds since the first epoch
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< the window's antenna position, ECEF
  std::vector<BiasSignal> sigs;
};

struct BiasVerdict {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< delta: where the code says the antenna is, ECEF, m
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 1e6;  ///< of delta, m^2
  double cost_window = 0.0;    ///< C(0)
  double cost_offset = 0.0;    ///< C(delta)
  int inliers_window = 0, inliers_offset = 0;
  int signals = 0;
  bool off = false;            ///< the window is called off by delta
};

class WindowBiasMonitor {
 public:
  explicit WindowBiasMonitor(BiasMonitorOptions opt) : opt_(opt) {}
  /// The signals of one epoch: the code of `sd` at the antenna position p (ECEF); `sigma_sd` is each
  /// signal's SD code sigma (m), non-finite or zero for a signal to leave out.
  void addEpoch(const gnss::SdEpoch& sd, const Eigen::Vector3d& p, const std::vector<double>& sigma_sd);
  /// The consensus over the buffer, every interval_s; nullopt between checks and before the buffer
  /// spans span_s / 2.
  std::optional<BiasVerdict> check();
  /// The window moved: earlier signals were taken at positions it no longer holds.
  void clear() { groups_.clear(); }

 private:
  double cost(const Eigen::Vector3d& delta, int* inliers) const;
  /// Least squares for delta over the inliers at `at`, clocks eliminated; returns N.
  Eigen::Matrix3d refine(const Eigen::Vector3d& at, Eigen::Vector3d* delta) const;
  BiasMonitorOptions opt_;
  std::deque<BiasGroup> groups_;
  double last_check_t_ = -1e300;
  std::optional<GpsTime> t0_;
  double last_t_ = 0.0;
  Eigen::Vector3d last_offset_ = Eigen::Vector3d::Zero();  ///< the previous check's delta: a hypothesis
  std::uint64_t rng_ = 0x9e3779b97f4a7c15ULL;
};

}  // namespace canyon::estimator
