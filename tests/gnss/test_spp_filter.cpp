// Doppler-aided SPP position filter: outlier gating, smoothing, restarts.
#include <random>

#include <gtest/gtest.h>

#include "gnss/spp_filter.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {

const Eigen::Vector3d kStart(-2418000.0, 5386000.0, 2405000.0);
const Eigen::Vector3d kVel(8.0, -3.0, 1.0);

// A valid fix at epoch k of a constant-velocity track: position noise sigma_m, exact velocity.
SppSolution fixAt(int k, double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma_m);
  SppSolution s;
  s.valid = true;
  s.time = GpsTime::fromWeekTow(2051, 1000.0 + k);
  s.pos = kStart + kVel * k + Eigen::Vector3d(n(rng), n(rng), n(rng));
  s.pos_cov = sigma_m * sigma_m * Eigen::Matrix3d::Identity();
  s.vel = kVel;
  s.has_velocity = true;
  s.vel_cov = 0.01 * Eigen::Matrix3d::Identity();
  s.dof = 5;
  s.chi2 = 5.0;
  return s;
}

Eigen::Vector3d truthAt(int k) { return kStart + kVel * k; }

}  // namespace

TEST(SppFilter, SmoothsNoiseAndGatesAGrossOutlier) {
  std::mt19937 rng(7);
  SppPositionFilter f;
  double raw2 = 0.0, filt2 = 0.0;
  for (int k = 0; k < 200; ++k) {
    SppSolution s = fixAt(k, 3.0, rng);
    if (k == 120) s.pos += Eigen::Vector3d(60.0, 0.0, 0.0);  // NLOS-like 60 m fault
    const SppFilterOutput o = f.update(s);
    if (k == 120) {
      EXPECT_TRUE(o.coasted);
      EXPECT_LT((o.pos - truthAt(k)).norm(), 5.0);
    }
    if (k >= 20) {
      raw2 += (s.pos - truthAt(k)).squaredNorm();
      filt2 += (o.pos - truthAt(k)).squaredNorm();
    }
  }
  EXPECT_LT(filt2, 0.25 * raw2);  // velocity-carried: far below the per-epoch scatter
}

TEST(SppFilter, RestartsWhenFixesDisagreeForTooLong) {
  std::mt19937 rng(3);
  SppFilterOptions opt;
  opt.max_coast_s = 5.0;
  SppPositionFilter f(opt);
  for (int k = 0; k < 30; ++k) f.update(fixAt(k, 2.0, rng));
  // From epoch 30 on the fixes jump 100 m (e.g. the filter was wrong): after > 5 s of coasting
  // the filter must follow the fixes again instead of locking them out forever.
  SppFilterOutput o;
  for (int k = 30; k < 40; ++k) {
    SppSolution s = fixAt(k, 2.0, rng);
    s.pos += Eigen::Vector3d(0.0, 100.0, 0.0);
    o = f.update(s);
  }
  EXPECT_FALSE(o.coasted);
  EXPECT_LT((o.pos - (truthAt(39) + Eigen::Vector3d(0.0, 100.0, 0.0))).norm(), 10.0);
}

TEST(SppFilter, GapRestartsFromTheFix) {
  std::mt19937 rng(5);
  SppPositionFilter f;
  for (int k = 0; k < 10; ++k) f.update(fixAt(k, 2.0, rng));
  SppSolution s = fixAt(100, 2.0, rng);  // 90 s later
  const SppFilterOutput o = f.update(s);
  EXPECT_FALSE(o.coasted);
  EXPECT_EQ(o.pos, s.pos);
}

TEST(SppFilter, WithoutVelocityTheFixDominates) {
  std::mt19937 rng(9);
  SppPositionFilter f;
  SppSolution a = fixAt(0, 2.0, rng), b = fixAt(1, 2.0, rng);
  a.has_velocity = b.has_velocity = false;
  f.update(a);
  const SppFilterOutput o = f.update(b);
  EXPECT_FALSE(o.coasted);
  EXPECT_LT((o.pos - b.pos).norm(), 0.05);  // prediction sigma 100 m vs fix sigma 2 m
}
