#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/geodesy.h"
#include "gnss/stochastic_model.h"

using namespace canyon;
using namespace canyon::gnss;

TEST(StochasticModel, ElevationModelOfThePaper) {
  EXPECT_DOUBLE_EQ(elevationVariance(0.3, 45 * kDeg), 0.09);
  EXPECT_DOUBLE_EQ(elevationVariance(0.3, 30 * kDeg), 0.09);
  EXPECT_NEAR(elevationVariance(0.3, 15 * kDeg), 0.09 / std::pow(std::sin(15 * kDeg), 2), 1e-12);
  // Continuous from below at 30 deg up to the factor 1/sin^2(30) = 4: the paper's model has a step.
  EXPECT_NEAR(elevationVariance(0.3, 29.999 * kDeg), 0.36, 1e-3);
}

namespace {
// Feeds 60 s of code and phase for one satellite: iono ramp (common, trend), code noise, and a
// multipath of amplitude `mp` with a 10 s period on the code only. Returns the mean code variance
// of the last 30 epochs.
double feed(CmpTracker& t, SatId sat, double mp, bool dual_freq_iono, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.3);
  double last_var = 0.0;
  for (int k = 0; k < 60; ++k) {
    const GpsTime time = GpsTime::fromWeekTow(2000, 1000.0 + k);
    const double iono = 3.0 + 0.02 * k;  // m, growing 2 cm/s
    const double range = 2.2e7 + 500.0 * k;
    const double code = range + iono + mp * std::sin(2 * kPi * k / 10.0) + noise(rng);
    const double phase = range - iono + 0.19 * 1234567.0;
    t.update(sat, '1', time, code, phase, false, dual_freq_iono ? 0.02 : kNaN);
    if (k >= 30) last_var += t.codeVariance(sat, '1', 60 * kDeg, 45.0) / 30.0;
  }
  return last_var;  // mean over the last 30 s: one 10-epoch window is a noisy variance estimate
}
}  // namespace

TEST(StochasticModel, CmpRmsWeightsMultipathNotIonosphere) {
  StochasticOptions o;
  o.model = StochasticModel::Cmp;
  std::mt19937 rng(11);
  CmpTracker t(o);
  const SatId clean{System::GPS, 1}, dirty{System::GPS, 2};
  const double v_clean = feed(t, clean, 0.0, false, rng);
  const double v_dirty = feed(t, dirty, 2.0, false, rng);
  // The clean satellite stays near the elevation model (0.09 m^2) despite the ionosphere ramp; a
  // 10-epoch variance estimate is noisy (chi-square, 9 dof), hence the margin.
  EXPECT_LT(v_clean, 0.09 * 2.5);
  // Multipath of 2 m amplitude (epoch differences ~1.2 m rms) is seen and weighted down.
  EXPECT_GT(v_dirty, 4.0 * v_clean);
  // With the ionosphere given from two frequencies the result is the same kind.
  CmpTracker t2(o);
  EXPECT_LT(feed(t2, clean, 0.0, true, rng), 0.09 * 2.5);
}

TEST(StochasticModel, CmpRestartsOnSlipAndElevationModeIgnoresIt) {
  StochasticOptions o;
  o.model = StochasticModel::Cmp;
  CmpTracker t(o);
  const SatId s{System::GAL, 5};
  std::mt19937 rng(5);
  feed(t, s, 2.0, false, rng);
  EXPECT_TRUE(std::isfinite(t.indicator(s, '1')));
  t.update(s, '1', GpsTime::fromWeekTow(2000, 1061.0), 2.2e7, 2.2e7, true);
  EXPECT_FALSE(std::isfinite(t.indicator(s, '1')));
  EXPECT_DOUBLE_EQ(t.codeVariance(s, '1', 60 * kDeg, 45.0), 0.09);  // back to the elevation model
  StochasticOptions e;
  CmpTracker te(e);
  feed(te, s, 2.0, false, rng);
  EXPECT_DOUBLE_EQ(te.codeVariance(s, '1', 60 * kDeg, 45.0), 0.09);
}

TEST(StochasticModel, PaperFormulaAsWrittenInvertsTheWeighting) {
  // sigma^2 = sigma0^2 / sin^2(dCMP): a clean satellite (dCMP ~ 0) gets a *larger* variance than
  // one with 1 m of multipath. This is why it is not the default (docs/rtk.md).
  StochasticOptions o;
  o.model = StochasticModel::Cmp;
  o.cmp_formula = CmpFormula::Paper;
  CmpTracker t(o);
  const SatId s{System::GPS, 3};
  const GpsTime t0 = GpsTime::fromWeekTow(2000, 0.0);
  t.update(s, '1', t0, 100.0, 0.0, false, 0.0);
  t.update(s, '1', t0 + 1.0, 100.01, 0.0, false, 0.0);  // dCMP = 1 cm
  const double v_small = t.codeVariance(s, '1', 60 * kDeg, 45.0);
  t.update(s, '1', t0 + 2.0, 101.01, 0.0, false, 0.0);  // dCMP = 1 m
  const double v_big = t.codeVariance(s, '1', 60 * kDeg, 45.0);
  EXPECT_GT(v_small, v_big);
  EXPECT_NEAR(v_big, 0.09 / std::pow(std::sin(1.0), 2), 1e-9);
}
