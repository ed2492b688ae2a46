#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/imu_synth.h"
#include "sim/reference_integrator.h"
#include "sim/world.h"

using namespace canyon;
using namespace canyon::sim;

namespace {

// Allan deviation at cluster time tau (non-overlapping clusters).
double allanDeviation(const std::vector<double>& y, double rate_hz, double tau_s) {
  const auto m = static_cast<std::size_t>(std::llround(tau_s * rate_hz));
  std::vector<double> avg;
  for (std::size_t k = 0; k + m <= y.size(); k += m) {
    double s = 0;
    for (std::size_t i = k; i < k + m; ++i) s += y[i];
    avg.push_back(s / static_cast<double>(m));
  }
  double sum = 0;
  for (std::size_t k = 0; k + 1 < avg.size(); ++k) sum += (avg[k + 1] - avg[k]) * (avg[k + 1] - avg[k]);
  return std::sqrt(sum / (2.0 * static_cast<double>(avg.size() - 1)));
}

World shortWorld(double duration_s, bool errors) {
  Scenario s;
  s.duration_s = duration_s;
  s.imu.errors = errors;
  s.traffic.vehicles_per_km = s.traffic.pedestrians_per_km = s.traffic.parked_per_km = 0.0;
  return buildWorld(s, 3);
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

}  // namespace

TEST(Imu, AtRestReadsGravityAndEarthRate) {
  const imu::LocalLevelFrame frame(Geodetic{22.3 * kDeg, 114.17 * kDeg, 5.0});
  BodyState b;
  b.p_w_b = {0, 0, 1.4};
  Eigen::Vector3d w, f;
  idealImu(b, frame, w, f);
  EXPECT_NEAR(f.z(), imu::normalGravity(22.3 * kDeg, 6.4), 1e-9);
  EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(w.norm(), kOmegaEarth, 1e-15);
  EXPECT_NEAR(w.y(), kOmegaEarth * std::cos(22.3 * kDeg), 1e-15);  // north component
  // One kilometre east, gravity leans towards the origin's vertical by 1000 / R.
  b.p_w_b = {1000, 0, 1.4};
  idealImu(b, frame, w, f);
  EXPECT_NEAR(std::atan2(f.x(), f.z()), 1000.0 / 6.38e6, 2e-6);
}

TEST(Imu, StrapdownOfIdealOutputReproducesTruth) {
  const World w = shortWorld(150.0, false);
  const auto samples = synthesizeImu(w.trajectory, w.frame, w.scenario.imu, 1, w.start, 150.0);
  ASSERT_EQ(samples.size(), 30000u);
  const double dt = 1.0 / w.scenario.imu.rate_hz;
  // From the start (standing, then driving off) and from a moving start with turns ahead.
  for (double t0 : {0.0, 60.0}) {
    const auto k0 = static_cast<std::size_t>(std::llround(t0 / dt));
    const BodyState s0 = w.trajectory.at(t0);
    ReferenceIntegrator ins(w.frame, {s0.p_w_b, s0.v_w_b, Eigen::Quaterniond(s0.R_w_b)});
    double heading_change = 0.0;
    for (std::size_t k = k0; k < k0 + 12000; ++k) {  // 60 s
      ins.step(samples[k], samples[k + 1], dt);
      heading_change += std::abs(samples[k].gyro_b.z()) * dt;
    }
    const BodyState s1 = w.trajectory.at(t0 + 60.0);
    const double pos_err = (ins.state().p_w - s1.p_w_b).norm();
    const double att_err_deg = angleBetween(ins.state().q_w_b, Eigen::Quaterniond(s1.R_w_b)) / kDeg;
    EXPECT_LT(pos_err, 0.5) << "from t = " << t0;
    EXPECT_LT(att_err_deg, 0.05) << "from t = " << t0;
    EXPECT_LT((ins.state().v_w - s1.v_w_b).norm(), 0.05) << "from t = " << t0;
    RecordProperty("pos_err_m_from_" + std::to_string(static_cast<int>(t0)), std::to_string(pos_err));
    RecordProperty("att_err_deg_from_" + std::to_string(static_cast<int>(t0)), std::to_string(att_err_deg));
    if (t0 > 0) {
      EXPECT_GT(heading_change, 1.0) << "the window should contain turns";
    }
  }
}

TEST(Imu, NoiseHasTheConfiguredDensity) {
  ImuSpec spec;  // mems
  spec.gyro_turn_on_bias = spec.accel_turn_on_bias = 0.0;
  ImuErrorModel model(spec, 11);
  const std::size_t n = static_cast<std::size_t>(3600 * spec.rate_hz);
  std::vector<std::vector<double>> gyro(3, std::vector<double>(n)), acc(3, std::vector<double>(n));
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Vector3d w, f;
    model.apply(zero, zero, w, f);
    for (int a = 0; a < 3; ++a) gyro[static_cast<std::size_t>(a)][k] = w[a], acc[static_cast<std::size_t>(a)][k] = f[a];
  }
  for (std::size_t a = 0; a < 3; ++a) {
    // White noise of density N has Allan deviation N / sqrt(tau); at tau = 1 s it is N.
    EXPECT_NEAR(allanDeviation(gyro[a], spec.rate_hz, 1.0) / spec.gyro_noise_density, 1.0, 0.1) << a;
    EXPECT_NEAR(allanDeviation(acc[a], spec.rate_hz, 1.0) / spec.accel_noise_density, 1.0, 0.1) << a;
  }
}

TEST(Imu, StaticSegmentOfADatasetShowsTheDensity) {
  Scenario s;
  s.duration_s = 400.0;
  s.trajectory.start_still_s = 450.0;  // standing all the time
  s.imu.grade = "tactical";
  ASSERT_TRUE(applyImuGrade(s.imu, "tactical"));
  const World w = buildWorld(s, 9);
  const auto samples = synthesizeImu(w.trajectory, w.frame, s.imu, 9, w.start, s.duration_s);
  std::vector<double> gz, ax;
  for (const auto& x : samples) gz.push_back(x.gyro_b.z()), ax.push_back(x.accel_b.x());
  EXPECT_NEAR(allanDeviation(gz, s.imu.rate_hz, 1.0) / s.imu.gyro_noise_density, 1.0, 0.1);
  EXPECT_NEAR(allanDeviation(ax, s.imu.rate_hz, 1.0) / s.imu.accel_noise_density, 1.0, 0.1);
}

TEST(Imu, SameSeedSameNumbers) {
  const World w = shortWorld(20.0, true);
  const auto a = synthesizeImu(w.trajectory, w.frame, w.scenario.imu, 5, w.start, 20.0);
  const auto b = synthesizeImu(w.trajectory, w.frame, w.scenario.imu, 5, w.start, 20.0);
  const auto c = synthesizeImu(w.trajectory, w.frame, w.scenario.imu, 6, w.start, 20.0);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].stamp_ns, b[k].stamp_ns);
    EXPECT_EQ(a[k].gyro_b, b[k].gyro_b);
    EXPECT_EQ(a[k].accel_b, b[k].accel_b);
    differs = differs || a[k].gyro_b != c[k].gyro_b;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a[1].stamp_ns - a[0].stamp_ns, 5'000'000);
  EXPECT_EQ(a[0].stamp_ns, w.start.ns);
}
