#pragma once
// The sliding window of GNSS epochs over one ceres::Problem — the estimator core that RTK uses
// and the fused modes extend with IMU and camera factors.
//
// State per epoch k (ECEF): p_k (3, antenna position), v_k (3), d_k (1, receiver clock drift, m/s).
// Inertial epochs (rtk-ins, inertial_model.h) add q_k (4, attitude body -> local ENU frame w, x y z w,
// ceres::EigenQuaternionManifold: tangent 3) and b_k (6, gyro and accelerometer biases); their p_k
// and v_k are then the IMU's (body origin's) position and velocity in ECEF, and the GNSS factors
// reach the antenna through the lever arm (body_offset_factor.h).
// Ambiguities: one single-difference ambiguity (cycles) per (satellite, band, arc); an arc ends at
// a cycle slip or loss of lock. When the window exceeds its size the oldest epoch is marginalized
// (Schur complement, marginalization.h), together with ambiguities no longer observed.
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "common/time.h"
#include "gnss/satellite_id.h"

namespace canyon::estimator {

struct EpochState {
  GpsTime time;
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  double d[1] = {0};
  double q[4] = {0, 0, 0, 1};  ///< inertial epochs: q_w_b, Eigen order x y z w
  double b[6] = {0, 0, 0, 0, 0, 0};  ///< inertial epochs: b_g (rad/s), b_a (m/s^2)
  bool inertial = false;
};

struct AmbiguityKey {
  gnss::SatId sat;
  char band = '1';
  int arc = 0;
  auto operator<=>(const AmbiguityKey&) const = default;
};

struct Ambiguity {
  double value[1] = {0};     ///< cycles
  GpsTime last_used;         ///< last epoch with a phase factor on it
  int epochs = 0;            ///< epochs observed on this arc
  bool held = false;         ///< has a hold constraint from a validated fix
};

class GnssWindow {
 public:
  explicit GnssWindow(int max_epochs);
  ~GnssWindow();
  GnssWindow(const GnssWindow&) = delete;
  GnssWindow& operator=(const GnssWindow&) = delete;

  ceres::Problem& problem() { return *problem_; }
  /// A new state; an inertial one also has the q (on the quaternion manifold) and b blocks.
  EpochState& addEpoch(GpsTime t, bool inertial = false);
  const ceres::Manifold* quaternionManifold() const { return &quat_; }
  std::deque<std::unique_ptr<EpochState>>& epochs() { return epochs_; }
  const std::deque<std::unique_ptr<EpochState>>& epochs() const { return epochs_; }
  EpochState* latest() { return epochs_.empty() ? nullptr : epochs_.back().get(); }
  EpochState* previous() { return epochs_.size() < 2 ? nullptr : epochs_[epochs_.size() - 2].get(); }

  /// Existing ambiguity or a new one initialised to `init` with a weak prior sigma (cycles).
  Ambiguity& ambiguity(const AmbiguityKey& k, double init, double prior_sigma_cyc, bool* created = nullptr);
  Ambiguity* findAmbiguity(const AmbiguityKey& k);
  std::map<AmbiguityKey, std::unique_ptr<Ambiguity>>& ambiguities() { return ambs_; }

  /// Marginalizes the oldest epochs beyond max_epochs and ambiguities unused in the window.
  void marginalizeOld();
  /// Drops everything (after a long outage or divergence).
  void reset();

  /// All variable parameter blocks in a fixed order: states oldest first (p, v, d[, q, b]), then
  /// ambiguities. Sizes in the information matrix are tangent sizes (q: 3).
  std::vector<double*> variableBlocks() const;
  /// The same blocks grouped: one group per epoch state, oldest first, then one of all ambiguities.
  std::vector<std::vector<double*>> variableGroups() const;

 private:
  int max_epochs_;
  ceres::EigenQuaternionManifold quat_;  // shared by every q block (the problem does not own it)
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<EpochState>> epochs_;
  std::map<AmbiguityKey, std::unique_ptr<Ambiguity>> ambs_;
};

}  // namespace canyon::estimator
