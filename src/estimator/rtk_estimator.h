#pragma once
// RTK in the sliding window: per epoch, single differences against the base, cycle-slip arcs,
// DD code and phase groups (one per system and band), Doppler, a constant-velocity motion model,
// a Ceres solve with residual-based outlier rejection, a check of the window's place against the
// code of the last seconds (bias_monitor.h), and integer ambiguity resolution of the window's
// float ambiguities with partial fixing and validation (optionally fix-and-hold).
// With enableInertial (rtk-ins) the same window is tightly coupled with the IMU: inertial states
// (inertial_model.h) joined by preintegration factors instead of the constant-velocity model, the
// GNSS factors at the antenna through the lever arm, and states on the IMU alone in outages
// (rtk_inertial.cpp).
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/bias_monitor.h"
#include "estimator/gnss_window.h"
#include "estimator/inertial_model.h"
#include "estimator/rejection.h"
#include "estimator/window_solver.h"
#include "gnss/cycle_slip.h"
#include "gnss/ephemeris.h"
#include "gnss/observation.h"
#include "gnss/single_difference.h"
#include "gnss/stochastic_model.h"

namespace canyon::estimator {

struct PhaseGroupRef;

struct RtkOptions {
  int window_epochs = 10;            ///< states in the sliding window
  double q_horizontal = 4.0;         ///< white-acceleration density, m^2/s^3 (vehicle)
  double q_vertical = 0.5;           ///< m^2/s^3
  double clock_drift_sigma = 2.0;    ///< random walk of the clock drift, m/s/sqrt(s)
  double sigma_doppler_mps = 0.1;    ///< zenith Doppler sigma, m/s
  double max_gap_s = 30.0;           ///< longer gaps reset the window
  double reset_distance_m = 100.0;   ///< a prediction this far from the SPP fix ...
  double reset_after_s = 1.0;        ///< ... for this long resets the window
  double max_age_s = 30.0;           ///< oldest usable base epoch
  double amb_prior_sigma_m = 30.0;   ///< initial prior of a new ambiguity, m
  double outlier_sigma = 4.0;        ///< reject DD residuals beyond this many sigma
  double innovation_gate_sigma = 4.0;  ///< rtk-ins: code innovation gate against the IMU prediction, 0 off
  /// Least prediction sigma in that gate, m. The window's own sigma is centimetres while its error
  /// in a canyon is metres; with a 1 m floor a window off by 10-20 m rejected the satellites that
  /// would have pulled it back (20 canyon seeds, rtk-ins: 8.71 m with 1 m, 7.56 m with 5 m).
  double innovation_gate_floor_m = 5.0;
  /// rtk-ins: satellites whose Doppler disagrees with the IMU-predicted velocity by this many
  /// sigma sit out the epoch (Doppler, code and phase: a moving reflection), 0 off. Forty canyon
  /// seeds, rtk-ins mean 3D RMS: 7.33 m off; 8.21 / 7.86 / 6.87 / 7.73 / 8.20 m at 2 / 2.5 / 3 /
  /// 4 / 6 (docs/rtk_ins.md, "Session 10"); 3 held on forty fresh seeds (7.38 -> 6.53 m).
  double doppler_gate_sigma = 3.0;
  /// Sigma of the predicted velocity in that gate, m/s. A heading a few degrees off at 5 m/s
  /// moves the predicted range rates by decimetres per second (0.1: 8.84 m on the forty seeds).
  double doppler_gate_floor_mps = 0.2;
  /// rtk-ins: the code's C/N0 slope, dB per decade of variance, in place of stochastic.cn0_slope_db
  /// (0: that one). 0.5 all but leaves out code more than a decibel past the tolerance: with the
  /// IMU carrying the window, fewer satellites cost less than their NLOS delay. rtk keeps 10: there
  /// the phase left without its code drags the float (forty canyon seeds, docs/rtk_ins.md,
  /// "Session 11": rtk 8.51 m with 0.5 against 7.96 m; rtk-ins 4.77 m against 6.87 m).
  double inertial_cn0_slope_db = 0.5;
  int max_outlier_rounds = 4;
  /// The window against the consensus of its code over the last seconds (bias_monitor.h); a window
  /// the consensus calls off is moved to it. "auto": with the IMU (rtk-ins) only; "on", "off".
  /// Eighty canyon seeds: rtk-ins 4.94 -> 4.12 m mean 3D RMS, rtk 7.66 -> 7.69 m with "on"
  /// (docs/rtk_ins.md, "Session 13").
  std::string bias_monitor = "auto";
  BiasMonitorOptions bias;
  double ratio_threshold = 3.0;      ///< LAMBDA ratio test
  double min_success_rate = 0.99;    ///< bootstrapped success rate of the fixed subset
  int min_fixed = 4;                 ///< fewest ambiguities in a fixed subset
  double min_fix_elevation_deg = 15.0;  ///< lower ambiguities are dropped first in partial fixing
  bool glonass_ar = false;           ///< fix GLONASS FDMA ambiguities (inter-frequency biases!)
  bool fix_and_hold = true;          ///< constrain validated fixes in later epochs
  /// Sigma of the hold constraint, cycles. Loose enough that a held wrong fix (in a canyon every
  /// fix is wrong, docs/rtk_ins.md) does not freeze the window's position error: 0.02 held the
  /// error of the first fix for the rest of the run (20 canyon seeds: 10.50 -> 8.58 m rtk).
  double hold_sigma_cyc = 0.2;
  double validation_sigma = 4.0;     ///< fixed phase residual bound, sigma
  int max_validation_rounds = 3;     ///< a refused fix loses its worst ambiguity and retries
  bool wide_lane_first = false;      ///< try wide lane first, then all; default: all, then wide lane
  /// Window solver: "dense" (estimator/window_solver.h, default) or "ceres" (ceres::Solve with
  /// sparse normal Cholesky); both minimize the same factors.
  std::string solver = "dense";
  gnss::StochasticOptions stochastic;
  gnss::SdOptions sd;
};

struct RtkEpochResult {
  GpsTime time;
  bool valid = false;
  int quality = 0;  ///< 1 fixed, 2 float, 4 code-only DGNSS, 7 IMU only (RTKLIB Q codes)
  /// ECEF: the antenna for rtk; the IMU (body origin) for rtk-ins, before its alignment too.
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();
  double ratio = 0.0;
  int num_fixed = 0;
  int num_sats = 0;
  double age_s = 0.0;
  int rejected = 0;  ///< DD observations rejected as outliers
  std::vector<Rejection> rejections;  ///< what `rejected` counts, one by one (a dropped epoch aside)
  bool restarted = false;  ///< the window restarted at this epoch (gap, divergence, far from SPP)
  bool has_attitude = false;  ///< inertial states
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();  ///< body -> ENU at the inertial origin
  std::string note;
};

class RtkEstimator {
 public:
  RtkEstimator(RtkOptions opt, const gnss::NavData& nav, const Eigen::Vector3d& base_pos);

  /// GLONASS frequency channels (slot -> k, from the RINEX headers) for the slip detectors'
  /// geometry-free and Melbourne-Wubbena tests on GLONASS; call before the first epoch.
  void setGlonassChannels(const std::map<int, int>& rover, const std::map<int, int>& base);

  /// Per-satellite screen of the next epoch from the robust SPP of the same rover epoch:
  /// variance factor >= 1 on the satellite's code (the inverse of its IGG-III weight), or
  /// +inf for a satellite SPP excluded (RAIM or robust rejection), whose code and phase are then
  /// left out. Satellites not listed get 1. In street canyons most large code errors are NLOS
  /// delays that the single-epoch robust SPP isolates better than the window's residual test,
  /// which removes one observation per re-solve.
  void setSatelliteScreen(std::map<gnss::SatId, double> code_variance_factor) { screen_ = std::move(code_variance_factor); }

  /// One rover epoch with its paired base epoch; `apriori` is e.g. the SPP position (needed
  /// before the window has a state). `state_time`: the true reception time of the state (rtk-ins,
  /// where the IMU runs on GPS time: the receiver time tag minus the receiver clock offset);
  /// default the rover epoch's time tag.
  RtkEpochResult process(const gnss::ObsEpoch& rover, const gnss::ObsEpoch& base, double age_s,
                         const Eigen::Vector3d& apriori, const std::optional<Eigen::Vector3d>& apriori_vel,
                         std::optional<GpsTime> state_time = std::nullopt);

  /// rtk-ins: couple the window with the IMU (call before the first epoch: it also sets the code's
  /// C/N0 slope, inertial_cn0_slope_db); `samples` must outlive the estimator.
  void enableInertial(const InertialOptions& opt, const imu::ImuSamples& samples);
  /// rtk-ins: a state at t on the IMU alone (GNSS outage); invalid without an inertial state.
  RtkEpochResult processImuOnly(GpsTime t);
  /// The inertial model (nullptr for rtk) and the latest state (nullptr if none).
  const InertialModel* inertial() const { return ins_.get(); }
  const EpochState* latestState() const { return window_.epochs().empty() ? nullptr : window_.epochs().back().get(); }

 private:
  struct ArcState {
    int arc = 0;                     // SD arc: +1 whenever the rover or base arc changes
    GpsTime last_t;
    int rover_arc = -1, base_arc = -1;  // the detectors' arc ids at the last epoch
    bool have = false;
  };
  void updateArcs(const gnss::SdEpoch& sd, double dt);
  /// Solves the window; reuse_linearization: only the outlier rounds changed it since the last solve.
  double solve(int max_iterations, bool reuse_linearization = false);
  void addDoppler(const gnss::SdEpoch& sd, EpochState& s, const std::set<gnss::SatId>& skip);
  void resolve(RtkEpochResult& out, const std::vector<PhaseGroupRef>& groups);
  class WindowCovariance;  ///< H^-1 columns of the window (rtk_fixing.cpp)
  /// Covariance of the latest state's position from the window's information matrix, for the
  /// epochs that resolve() does not see (IMU only, GNSS dropped); nullopt if H is singular.
  std::optional<Eigen::Matrix3d> latestPositionCovariance();
  void resetWindow();
  /// Moves the whole window by delta (ECEF, m), its prior and ambiguities along (rtk_fixing.cpp).
  void translateWindow(const Eigen::Vector3d& delta);
  /// Feeds the bias monitor this epoch's code at the solved antenna of s and acts on its verdict.
  void checkBias(const gnss::SdEpoch& sd, EpochState& s, const std::set<gnss::SatId>& reflections,
                 RtkEpochResult& out);
  // rtk_inertial.cpp: the state of a new epoch and its motion factors (inertial when possible).
  EpochState& addState(GpsTime t, EpochState* prev, double dt, const Eigen::Vector3d& p0,
                       const std::optional<EpochState>& predicted, const std::optional<Eigen::Vector3d>& apriori_vel);
  EpochState* startInertial(GpsTime t, EpochState* prev, double dt, const Eigen::Vector3d& p0,
                            const std::optional<Eigen::Vector3d>& apriori_vel);
  void antennaToBodyOrigin(RtkEpochResult& out) const;  ///< rtk-ins before the alignment
  void addNonHolonomic(EpochState& s);  ///< rtk-ins, ins.nhc: the vehicle's no-side-slip factor on s
  std::optional<EpochState> predictState(const EpochState& prev, GpsTime t) const;
  Eigen::Vector3d antenna(const EpochState& s) const;
  Eigen::Vector3d antennaVelocity(const EpochState& s) const;  ///< v + R (w x l) for rtk-ins
  /// The blocks and the factor of a GNSS factor on the antenna position (or velocity) of s.
  std::vector<double*> antennaBlocks(EpochState& s, double* x) const;
  ceres::CostFunction* atAntenna(ceres::CostFunction* f, const EpochState& s, bool velocity) const;
  void finishInertial(RtkEpochResult& out, EpochState& s);

  RtkOptions opt_;
  const gnss::NavData& nav_;
  Eigen::Vector3d base_pos_;
  Eigen::Matrix3d R_enu_ecef_;
  GnssWindow window_;
  std::unique_ptr<InertialModel> ins_;
  DenseWindowSolver dense_;
  bool information_fresh_ = false;  ///< dense_.information() is at the window's current state
  std::optional<GpsTime> far_since_;  ///< first epoch of the current run of far SPP fixes
  std::vector<ceres::ResidualBlockId> epoch_gnss_;  ///< GNSS residual blocks of the current epoch
  double last_pos_sigma_m_ = 1e9;  ///< position sigma of the last epoch's solution
  gnss::CmpTracker cmp_;
  std::map<std::pair<gnss::SatId, char>, ArcState> arcs_;
  gnss::CycleSlipDetector rover_slips_, base_slips_;
  GpsTime last_base_time_{std::numeric_limits<int64_t>::min()};
  std::map<gnss::SatId, double> last_gf_;  ///< rover geometry-free phase, m (CMP ionosphere)
  std::map<gnss::SatId, double> screen_;   ///< setSatelliteScreen
  WindowBiasMonitor bias_monitor_;
  /// Per (satellite, band): its latest position (ECEF) and wavelength, for translateWindow.
  std::map<std::pair<gnss::SatId, char>, std::pair<Eigen::Vector3d, double>> last_los_;
};

}  // namespace canyon::estimator
