#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/geodesy.h"
#include "gnss/cn0_template.h"
#include "gnss/stochastic_model.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {
// LOS C/N0 of the template's shape: z - 15 (1 - sin el)^2.
double losCn0(double zenith, double el) {
  const double x = 1.0 - std::sin(el);
  return zenith - 15.0 * x * x;
}
}  // namespace

TEST(Cn0Template, LearnsTheLosCurveOfEachSystemAndBand) {
  Cn0Template t;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> el(10 * kDeg, 90 * kDeg);
  std::normal_distribution<double> scatter(0.0, 2.0);
  for (int i = 0; i < 2000; ++i) {
    const double e1 = el(rng), e2 = el(rng);
    t.observe(System::GPS, '1', e1, losCn0(47.0, e1) + scatter(rng));
    t.observe(System::GPS, '2', e2, losCn0(38.0, e2) + scatter(rng));  // L2 arrives 9 dB weaker
  }
  // The 0.75 quantile lies 0.67 sigma (1.3 dB) above the LOS median, at every elevation.
  for (double e : {15.0, 40.0, 80.0}) {
    EXPECT_NEAR(t.expected(System::GPS, '1', e * kDeg), losCn0(47.0, e * kDeg) + 1.35, 0.4) << e;
    EXPECT_NEAR(t.expected(System::GPS, '2', e * kDeg), losCn0(38.0, e * kDeg) + 1.35, 0.4) << e;
  }
  // A clean L2 signal is not weak for its band, though it would be 9 dB weak for L1.
  EXPECT_LT(t.deficit(System::GPS, '2', 50 * kDeg, losCn0(38.0, 50 * kDeg)), 2.0);
  EXPECT_GT(t.deficit(System::GPS, '1', 50 * kDeg, losCn0(38.0, 50 * kDeg)), 9.0);
  // Nothing learned for Galileo yet.
  EXPECT_TRUE(std::isnan(t.expected(System::GAL, '1', 50 * kDeg)));
}

TEST(Cn0Template, HalfTheSignalsReflectedStillFindsTheLosLevel) {
  // The street canyon of the simulator: about half of the tracked signals are NLOS, 9 dB down
  // with 3 dB of spread. The template moves by less than 1.5 dB, and a typical NLOS signal stays
  // about 8 dB below it while a LOS one is within the tolerance.
  Cn0Template clean, canyon_mix;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> el(15 * kDeg, 90 * kDeg);
  std::normal_distribution<double> los(0.0, 2.0), nlos(-9.0, 3.0);
  for (int i = 0; i < 4000; ++i) {
    const double e = el(rng);
    clean.observe(System::BDS, '2', e, losCn0(45.0, e) + los(rng));
    canyon_mix.observe(System::BDS, '2', e, losCn0(45.0, e) + (i % 2 ? los(rng) : nlos(rng)));
  }
  const double e = 45 * kDeg;
  const double drop = clean.expected(System::BDS, '2', e) - canyon_mix.expected(System::BDS, '2', e);
  EXPECT_GT(drop, 0.0);
  EXPECT_LT(drop, 1.5);
  EXPECT_GT(canyon_mix.deficit(System::BDS, '2', e, losCn0(45.0, e) - 9.0), 7.5);
  EXPECT_LT(canyon_mix.deficit(System::BDS, '2', e, losCn0(45.0, e)), 2.0);
}

TEST(Cn0Template, UnknownUntilEnoughSamplesAndIgnoresGarbage) {
  Cn0TemplateOptions o;
  o.min_samples = 20;
  Cn0Template t(o);
  for (double bad : {std::nan(""), 0.0, -5.0, std::numeric_limits<double>::infinity()}) t.observe(System::GPS, '1', 0.5, bad);
  t.observe(System::GPS, '1', std::nan(""), 45.0);
  EXPECT_TRUE(std::isnan(t.expected(System::GPS, '1', 0.5)));
  for (int i = 0; i < 19; ++i) t.observe(System::GPS, '1', kPi / 2, 45.0);
  EXPECT_TRUE(std::isnan(t.expected(System::GPS, '1', kPi / 2)));
  t.observe(System::GPS, '1', kPi / 2, 45.0);
  EXPECT_NEAR(t.expected(System::GPS, '1', kPi / 2), 45.0, 0.25);  // one 0.25 dB histogram bin
  EXPECT_TRUE(std::isnan(t.deficit(System::GPS, '1', kPi / 2, std::nan(""))));
  // Out-of-range values land in the end bins instead of indexing past them.
  t.observe(System::GPS, '1', kPi / 2, 1e9);
  EXPECT_TRUE(std::isfinite(t.expected(System::GPS, '1', kPi / 2)));
}

TEST(StochasticModel, Cn0DeficitBeyondTheToleranceScalesCodeAndPhase) {
  StochasticOptions o;  // tolerance 2 dB, slope 10 dB
  CmpTracker t(o);
  const SatId g{System::GPS, 5};
  const double zenith = 47.125;  // a histogram bin centre: the template reproduces it exactly
  for (int i = 0; i < 30; ++i) t.observeCn0(g, '1', kPi / 2, zenith);
  const double el = kPi / 2;
  const double code0 = elevationVariance(o.sigma0_code_m, el), phase0 = elevationVariance(o.sigma0_phase_m, el);
  // Within the tolerance: the elevation model alone.
  EXPECT_DOUBLE_EQ(t.codeVariance(g, '1', el, zenith - 1.5), code0);
  EXPECT_DOUBLE_EQ(t.codeVariance(g, '1', el, zenith + 6.0), code0);  // stronger than LOS
  // 12 dB down: 10^((12 - 2) / 10) = 10 on both.
  EXPECT_NEAR(t.codeVariance(g, '1', el, zenith - 12.0) / code0, 10.0, 1e-9);
  EXPECT_NEAR(t.phaseVariance(g, '1', el, zenith - 12.0) / phase0, 10.0, 1e-9);
  // A band with nothing learned yet, or C/N0 missing: weight 1.
  EXPECT_DOUBLE_EQ(t.codeVariance(g, '2', el, 20.0), code0);
  EXPECT_DOUBLE_EQ(t.codeVariance(g, '1', el, std::nan("")), code0);

  o.cn0_weights_phase = false;
  CmpTracker code_only(o);
  for (int i = 0; i < 30; ++i) code_only.observeCn0(g, '1', kPi / 2, zenith);
  EXPECT_NEAR(code_only.codeVariance(g, '1', el, zenith - 12.0) / code0, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(code_only.phaseVariance(g, '1', el, zenith - 12.0), phase0);

  // Code and phase each have their own tolerance and slope: rtk-ins' steep code slope (0.5 dB per
  // decade) all but removes the code of a signal 4 dB down, 10^((4 - 2) / 0.5) = 10^4, while its
  // phase keeps the thermal-noise law, 10^((4 - 3) / 10).
  o.cn0_weights_phase = true;
  o.cn0_slope_db = 0.5;
  o.cn0_phase_tolerance_db = 3.0;
  CmpTracker steep(o);
  for (int i = 0; i < 30; ++i) steep.observeCn0(g, '1', kPi / 2, zenith);
  EXPECT_NEAR(steep.codeVariance(g, '1', el, zenith - 4.0) / code0, 1e4, 1e-6);
  EXPECT_NEAR(steep.phaseVariance(g, '1', el, zenith - 4.0) / phase0, std::pow(10.0, 0.1), 1e-9);
  EXPECT_DOUBLE_EQ(steep.phaseVariance(g, '1', el, zenith - 2.5), phase0);  // within the phase's tolerance
  EXPECT_DOUBLE_EQ(steep.codeVariance(g, '1', el, zenith - 1.5), code0);

  o.cn0_weighting = false;
  CmpTracker off(o);
  for (int i = 0; i < 30; ++i) off.observeCn0(g, '1', kPi / 2, zenith);
  EXPECT_DOUBLE_EQ(off.codeVariance(g, '1', el, zenith - 12.0), code0);
}
