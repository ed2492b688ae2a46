// The rtk-ins window on a synthetic run: the analytic trajectory of the IMU tests (tests/imu),
// noisy biased IMU samples at 200 Hz, DD code and phase at 5 Hz from a base 600 m away, generated
// at the antenna (lever arm), the ambiguities known (held constant: this tests the coupling, not
// the fixing). The window (GnssWindow + InertialModel + the rtk-ins factors, 10 states) must
// converge to the truth from a 5 deg yaw error and unknown biases (asserted after 20 s), keep the drift bounded over a
// 10 s GNSS outage bridged by IMU-only states, and recover when GNSS returns.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include <ceres/ceres.h>

#include "../imu/imu_test_trajectory.h"
#include "common/geodesy.h"
#include "estimator/body_offset_factor.h"
#include "estimator/dd_factors.h"
#include "estimator/gnss_window.h"
#include "estimator/inertial_model.h"
#include "estimator/motion_factors.h"

using namespace canyon;
using namespace canyon::estimator;
using imu::test::kOrigin;
using imu::test::kT0;
using imu::test::TruthTrajectory;

namespace {

constexpr int64_t kImuStep = 5'000'000;   // 200 Hz
constexpr int64_t kGnssStep = 200'000'000;  // 5 Hz
const Eigen::Vector3d kLever(0.2, 0.1, 0.45);

struct Sim {
  TruthTrajectory traj{imu::LocalLevelFrame(kOrigin)};
  imu::ImuBias bias{Eigen::Vector3d(1e-3, -2e-3, 5e-4), Eigen::Vector3d(0.05, -0.03, 0.04)};
  imu::ImuNoise noise;
  imu::ImuSamples samples;
  Eigen::Vector3d base_e;
  std::vector<Eigen::Vector3d> sats;
  std::mt19937 rng{7};

  explicit Sim(double duration_s) {
    samples = traj.samples(kT0, kT0 + static_cast<int64_t>(duration_s * 1e9), kImuStep, bias);
    std::normal_distribution<double> n(0.0, 1.0);
    const double sg = noise.gyro_noise_density * std::sqrt(200.0), sa = noise.accel_noise_density * std::sqrt(200.0);
    for (auto& s : samples) {
      s.gyro_b += sg * Eigen::Vector3d(n(rng), n(rng), n(rng));
      s.accel_b += sa * Eigen::Vector3d(n(rng), n(rng), n(rng));
    }
    const imu::LocalLevelFrame& fr = traj.frame();
    base_e = fr.toEcef(Eigen::Vector3d(400.0, -450.0, 2.0));
    const double az[] = {0.3, 1.1, 1.9, 2.6, 3.4, 4.2, 5.0, 5.8}, el[] = {1.3, 0.5, 0.8, 0.35, 0.9, 0.6, 0.45, 1.0};
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d enu(std::cos(el[i]) * std::sin(az[i]), std::cos(el[i]) * std::cos(az[i]), std::sin(el[i]));
      sats.push_back(fr.toEcef(enu * 2.02e7));
    }
  }
  Eigen::Vector3d truthEcef(int64_t t) const { return traj.frame().toEcef(traj.p(TruthTrajectory::seconds(t))); }
  Eigen::Vector3d antennaEcef(int64_t t) const {
    const double s = TruthTrajectory::seconds(t);
    return traj.frame().toEcef(traj.p(s) + traj.R(s) * kLever);
  }
  // A DD group with noise; lambda = 0: code (sigma 0.3 m SD), else phase (3 mm SD, N_i = 2i - 3).
  std::vector<DdSatellite> group(int64_t t, double lambda) {
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d p = antennaEcef(t);
    std::vector<DdSatellite> g;
    for (std::size_t i = 0; i < sats.size(); ++i) {
      DdSatellite d;
      d.sat_pos_rover = sats[i];
      d.base_range_m = sagnacRange(sats[i], base_e);
      d.wavelength_m = lambda;
      d.sd_sigma_m = lambda > 0 ? 0.003 : 0.3;
      d.sd_obs_m = sagnacRange(sats[i], p) - d.base_range_m + lambda * (2.0 * static_cast<double>(i) - 3.0) +
                   d.sd_sigma_m * n(rng);
      g.push_back(d);
    }
    return g;
  }
};

class InsWindowRun {
 public:
  explicit InsWindowRun(Sim& sim) : sim_(sim), window_(10), ins_(options(sim), sim.samples) {
    ins_.setOrigin(sim.truthEcef(kT0));
    for (std::size_t i = 0; i < sim.sats.size(); ++i) amb_.push_back(2.0 * static_cast<double>(i) - 3.0);
  }
  static InertialOptions options(const Sim& sim) {
    InertialOptions o;
    o.lever_arm_b = kLever;
    o.noise = sim.noise;
    return o;
  }
  // One epoch at t; with_gnss false: the state rests on the IMU alone.
  void epoch(int64_t t, bool with_gnss) {
    EpochState* prev = window_.latest();
    const GpsTime gt{t};
    EpochState& s = window_.addEpoch(gt, true);
    if (!prev) {
      const imu::NavState n = sim_.traj.nav(t);
      imu::NavState x = n;
      x.q_w_b = n.q_w_b * Eigen::Quaterniond(Eigen::AngleAxisd(5.0 * kDeg, Eigen::Vector3d::UnitZ()));
      // As the estimator starts: the antenna from a code solution, the IMU below it through the
      // (wrong) attitude.
      const double ts = TruthTrajectory::seconds(t);
      x.p_w = sim_.traj.p(ts) + sim_.traj.R(ts) * kLever - x.q_w_b * kLever + Eigen::Vector3d(0.3, -0.2, 0.4);
      x.v_w += Eigen::Vector3d(0.05, -0.05, 0.02);
      ins_.setNavState(x, s);
      InertialInit init;
      init.gyro_bias_sigma = 5e-3;
      window_.problem().AddResidualBlock(ins_.initPrior(s, init, window_.quaternionManifold()), nullptr, s.q, s.b);
    } else {
      ASSERT_TRUE(ins_.predict(*prev, gt, s));
      window_.problem().AddResidualBlock(ins_.imuFactor(*prev, s), nullptr,
                                         {prev->q, prev->p, prev->v, prev->b, s.q, s.p, s.v, s.b});
    }
    if (with_gnss) {
      window_.problem().AddResidualBlock(new BodyOffsetFactor(new DdCodeFactor(sim_.group(t, 0.0)), kLever, ins_.R_e_w()),
                                         nullptr, s.p, s.q);
      std::vector<double*> params{s.p, s.q};
      for (double& a : amb_) params.push_back(&a);
      window_.problem().AddResidualBlock(new BodyOffsetFactor(new DdPhaseFactor(sim_.group(t, 0.19)), kLever, ins_.R_e_w()),
                                         nullptr, params);
      for (double& a : amb_) window_.problem().SetParameterBlockConstant(&a);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = 10;
    // Ceres' parameter test is relative to |x|, and ECEF positions make |x| 6e6 m per state: its
    // default calls any step under 6 cm per state (several degrees of attitude) converged. It
    // stopped the first solve 3 deg off in yaw, which took 20 s to recover; the function
    // tolerance decides here instead.
    so.parameter_tolerance = 1e-30;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &window_.problem(), &sum);
    window_.marginalizeOld();
  }
  double positionError(int64_t t) {
    return (Eigen::Map<const Eigen::Vector3d>(window_.latest()->p) - sim_.truthEcef(t)).norm();
  }
  double attitudeErrorDeg(int64_t t) {
    return ins_.navState(*window_.latest()).q_w_b.angularDistance(sim_.traj.nav(t).q_w_b) / kDeg;
  }
  Eigen::Vector3d attitudeErrorVec(int64_t t) {  // rotation vector of R_est R_true^T in w, rad
    const Eigen::Quaterniond d = ins_.navState(*window_.latest()).q_w_b * sim_.traj.nav(t).q_w_b.inverse();
    const Eigen::AngleAxisd aa(d);
    return aa.angle() * aa.axis();
  }
  double antennaError(int64_t t) { return (ins_.antennaPosition(*window_.latest()) - sim_.antennaEcef(t)).norm(); }
  Eigen::Vector3d gyroBias() { return Eigen::Map<const Eigen::Vector3d>(window_.latest()->b); }

 private:
  Sim& sim_;
  GnssWindow window_;
  InertialModel ins_;
  std::vector<double> amb_;
};

}  // namespace

TEST(RtkInsWindow, ConvergesToTruthAndBridgesAnOutage) {
  Sim sim(45.0);
  InsWindowRun run(sim);
  const int64_t outage0 = kT0 + 25 * kNsPerSec, outage1 = outage0 + 10 * kNsPerSec;
  double max_err_converged = 0.0, max_att_converged = 0.0, err_outage_end = 0.0, err_recovered = 0.0;
  for (int64_t t = kT0; t <= kT0 + 44 * kNsPerSec; t += kGnssStep) {
    const bool gnss = t < outage0 || t >= outage1;
    run.epoch(t, gnss);
    const double e = run.positionError(t);
    if (std::getenv("INS_DEBUG") && ((t - kT0) % kNsPerSec == 0 || t - kT0 < kNsPerSec)) { const Eigen::Vector3d a = run.attitudeErrorVec(t) / kDeg; std::printf("t=%.1f err=%.4f ant=%.4f att=%.3f (E %.2f N %.2f U %.2f)\n", TruthTrajectory::seconds(t), e, run.antennaError(t), run.attitudeErrorDeg(t), a.x(), a.y(), a.z()); }
    if (t >= kT0 + 20 * kNsPerSec && t < outage0) {
      max_err_converged = std::max(max_err_converged, e);
      max_att_converged = std::max(max_att_converged, run.attitudeErrorDeg(t));
    }
    if (t == outage1 - kGnssStep) err_outage_end = e;
    if (t >= outage1 + 4 * kNsPerSec) err_recovered = std::max(err_recovered, e);
  }
  std::printf("converged: max 3D error %.4f m, attitude %.3f deg; outage end %.3f m; recovered max %.4f m\n",
              max_err_converged, max_att_converged, err_outage_end, err_recovered);
  // Yaw is observable only through the horizontal accelerations (about 1 m/s^2 here): from 5 deg
  // it takes about 5 s; the figures below are asserted from 20 s on.
  EXPECT_LT(max_err_converged, 0.01);
  EXPECT_LT(max_att_converged, 1.0);
  EXPECT_LT(err_outage_end, 0.45);  // 10 s on the IMU alone
  EXPECT_LT(err_recovered, 0.01);
  std::printf("gyro bias error %.2e rad/s\n", (run.gyroBias() - sim.bias.gyro).norm());
  EXPECT_LT((run.gyroBias() - sim.bias.gyro).norm(), 1e-3);
}
