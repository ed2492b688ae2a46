// The window's bias monitor: the consensus of seconds of code against the window
// (estimator/bias_monitor.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "common/geodesy.h"
#include "estimator/bias_monitor.h"
#include "estimator/dd_factors.h"

using namespace canyon;
using namespace canyon::estimator;

namespace {

const Eigen::Vector3d kStart(-2417534.8, 5386366.8, 2405058.8);
const Eigen::Vector3d kBase = kStart + Eigen::Vector3d(700.0, -500.0, 300.0);

struct Sky {
  Eigen::Matrix3d R_ecef_enu;  ///< columns: east, north, up at kStart
  std::vector<Eigen::Vector3d> sats;
};

Sky sky(int n) {
  Sky s;
  const Geodetic g = ecefToGeodetic(kStart);
  s.R_ecef_enu = rotEcefToEnu(g.lat, g.lon).transpose();
  for (int i = 0; i < n; ++i) {
    const double az = 2.0 * M_PI * i / n, el = 0.35 + 0.15 * (i % 5);
    const Eigen::Vector3d u_enu(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    s.sats.push_back(kStart + 2.2e7 * (s.R_ecef_enu * u_enu));
  }
  return s;
}

// Five seconds at 10 Hz of one GPS group: the antenna at kStart + speed * t east, the window at
// that position minus `offset` (ENU, m). Satellites listed in `nlos` get a delay that changes as
// the antenna moves (5-30 m, a new draw every metre); `nlos_sigma` is their SD sigma, 0.5 m for
// the others; 0.3 m of noise on all.
struct Drive {
  std::optional<BiasVerdict> last;
  Eigen::Matrix3d R_ecef_enu;
};

Drive simulate(const Eigen::Vector3d& offset_enu, double speed_mps, const std::vector<int>& nlos, double nlos_sigma,
             BiasMonitorOptions opt = {}) {
  const Sky s = sky(10);
  WindowBiasMonitor mon(opt);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> delay(5.0, 30.0);
  std::vector<double> nlos_delay(s.sats.size(), 0.0);
  int last_metre = -1;
  Drive out;
  out.R_ecef_enu = s.R_ecef_enu;
  const GpsTime t0 = GpsTime::fromWeekTow(2300, 100000.0);
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d truth = kStart + s.R_ecef_enu * Eigen::Vector3d(speed_mps * t, 0.0, 0.0);
    const Eigen::Vector3d window = truth - s.R_ecef_enu * offset_enu;
    if (const int metre = static_cast<int>(speed_mps * t); metre != last_metre) {
      last_metre = metre;
      for (int i : nlos) nlos_delay[static_cast<std::size_t>(i)] = delay(rng);
    }
    gnss::SdEpoch sd;
    sd.time = t0 + t;
    std::vector<double> sigma;
    for (std::size_t i = 0; i < s.sats.size(); ++i) {
      gnss::SignalSd x;
      x.sat = gnss::SatId{gnss::System::GPS, static_cast<uint8_t>(i + 1)};
      x.band = '1';
      x.sat_pos_rover = s.sats[i];
      x.base_range_m = sagnacRange(s.sats[i], kBase);
      x.code_m = sagnacRange(s.sats[i], truth) - x.base_range_m + 1234.5 + nlos_delay[i] + noise(rng);
      sd.signals.push_back(x);
      sigma.push_back(nlos_delay[i] > 0.0 ? nlos_sigma : 0.5);
    }
    mon.addEpoch(sd, window, sigma);
    if (auto v = mon.check()) out.last = v;
  }
  return out;
}

Eigen::Vector3d enu(const Drive& r, const Eigen::Vector3d& ecef) { return r.R_ecef_enu.transpose() * ecef; }

}  // namespace

// A window 9 m off (the canyon's typical size) while driving at 8 m/s, three of ten satellites
// NLOS and not marked by their C/N0 (same sigma as LOS): the consensus is the window's offset.
TEST(BiasMonitor, FindsTheOffsetOfAMovingWindowDespiteUnmarkedNlos) {
  const Eigen::Vector3d offset(3.0, -6.0, -5.5);
  const Drive r = simulate(offset, 8.0, {1, 4, 7}, 0.5);
  ASSERT_TRUE(r.last.has_value());
  EXPECT_TRUE(r.last->off);
  EXPECT_LT((enu(r, r.last->offset) - offset).norm(), 0.6) << enu(r, r.last->offset).transpose();
  EXPECT_GT(r.last->cost_window - r.last->cost_offset, 800.0);
  // The covariance is honest: the error is within three of its sigmas in every direction.
  const Eigen::Vector3d e = r.last->offset - r.R_ecef_enu * offset;
  EXPECT_LT(e.dot(r.last->covariance.inverse() * e), 3.0 * 3.0 * 3.0);
}

// A window that is right stays alone, NLOS or not.
TEST(BiasMonitor, LeavesARightWindowAlone) {
  const Drive r = simulate(Eigen::Vector3d::Zero(), 8.0, {1, 4, 7}, 0.5);
  ASSERT_TRUE(r.last.has_value());
  EXPECT_FALSE(r.last->off);
  EXPECT_LT(r.last->offset.norm(), 1.0);
}

// Standing still, the delays do not change: five seconds are one draw, not fifty. The same
// offset is found but its sigma is too wide to act on.
TEST(BiasMonitor, AStandstillIsOneDraw) {
  const Eigen::Vector3d offset(3.0, -6.0, -5.5);
  const Drive moving = simulate(offset, 8.0, {}, 0.5);
  const Drive still = simulate(offset, 0.0, {}, 0.5);
  ASSERT_TRUE(moving.last && still.last);
  EXPECT_TRUE(moving.last->off);
  EXPECT_FALSE(still.last->off);
  EXPECT_LT((enu(still, still.last->offset) - offset).norm(), 0.6);
  EXPECT_GT(still.last->covariance.trace(), 10.0 * moving.last->covariance.trace());
}

// A consensus beyond max_offset_m is found but not acted on (reflections off one wall agree on
// the antenna's mirror image), and no nearer, partial hypothesis stands in for it.
TEST(BiasMonitor, DoesNotActBeyondItsBound) {
  BiasMonitorOptions opt;
  opt.max_offset_m = 15.0;
  const Eigen::Vector3d offset(12.0, -12.0, 8.0);
  const Drive r = simulate(offset, 8.0, {}, 0.5, opt);
  ASSERT_TRUE(r.last.has_value());
  EXPECT_FALSE(r.last->off);
  EXPECT_LT((enu(r, r.last->offset) - offset).norm(), 0.6);
}
