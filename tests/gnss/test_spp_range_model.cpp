// Code selection, group delays and ionosphere model choice of the SPP pseudorange model.
#include <cmath>

#include <gtest/gtest.h>

#include "gnss/atmosphere.h"
#include "gnss/spp_range_model.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {

SignalObs code(char band, char attr, double pr = 2.2e7) {
  SignalObs s;
  s.band = band;
  s.attr = attr;
  s.code_m = pr;
  return s;
}

SatObs sat(System sys, int prn, std::vector<SignalObs> sigs) {
  SatObs so;
  so.sat = SatId{sys, static_cast<uint8_t>(prn)};
  so.signals = std::move(sigs);
  return so;
}

}  // namespace

TEST(SppSignal, PreferenceOrderPerSystem) {
  auto g = sat(System::GPS, 3, {code('2', 'W'), code('1', 'W'), code('1', 'C')});
  EXPECT_EQ(selectSppSignal(g)->code(), "1C");
  g.signals[2].code_m = kNaN;  // no C/A code: other band-1 code
  EXPECT_EQ(selectSppSignal(g)->code(), "1W");
  auto e = sat(System::GAL, 11, {code('5', 'Q'), code('1', 'X')});
  EXPECT_EQ(selectSppSignal(e)->code(), "1X");
  auto c = sat(System::BDS, 20, {code('1', 'P'), code('6', 'I'), code('2', 'I')});
  EXPECT_EQ(selectSppSignal(c)->code(), "2I");
  c.signals[2].code_m = kNaN;
  EXPECT_EQ(selectSppSignal(c)->code(), "1P");  // B1C when B1I is missing
  auto r = sat(System::GLO, 5, {code('2', 'C'), code('1', 'C')});
  EXPECT_EQ(selectSppSignal(r)->code(), "1C");
  auto none = sat(System::GPS, 1, {code('5', 'Q')});
  EXPECT_EQ(selectSppSignal(none), nullptr);
}

TEST(SppSignal, Frequencies) {
  const SatId c{System::BDS, 8}, r{System::GLO, 2};
  EXPECT_DOUBLE_EQ(signalFrequency(c, code('2', 'I'), 0), 1561.098e6);
  EXPECT_DOUBLE_EQ(signalFrequency(c, code('1', 'I'), 0), 1561.098e6);  // RINEX 3.01 naming
  EXPECT_DOUBLE_EQ(signalFrequency(c, code('1', 'P'), 0), 1575.42e6);
  EXPECT_DOUBLE_EQ(signalFrequency(r, code('1', 'C'), -4), 1602.0e6 - 4 * 0.5625e6);
}

TEST(SppGroupDelay, PerSystemAndSignal) {
  const std::array<double, 2> tgd{-1.0e-8, 2.0e-8};
  const double g12 = std::pow(1575.42 / 1227.60, 2.0);
  EXPECT_DOUBLE_EQ(groupDelay({System::GPS, 1}, code('1', 'C'), tgd, false), -1.0e-8);
  EXPECT_DOUBLE_EQ(groupDelay({System::GPS, 1}, code('2', 'W'), tgd, false), g12 * -1.0e-8);
  EXPECT_DOUBLE_EQ(groupDelay({System::GAL, 1}, code('1', 'C'), tgd, true), -1.0e-8);   // F/NAV
  EXPECT_DOUBLE_EQ(groupDelay({System::GAL, 1}, code('1', 'C'), tgd, false), 2.0e-8);   // I/NAV
  EXPECT_DOUBLE_EQ(groupDelay({System::BDS, 1}, code('2', 'I'), tgd, false), -1.0e-8);  // TGD1
  EXPECT_DOUBLE_EQ(groupDelay({System::BDS, 1}, code('7', 'I'), tgd, false), 2.0e-8);   // TGD2
  EXPECT_DOUBLE_EQ(groupDelay({System::BDS, 1}, code('6', 'I'), tgd, false), 0.0);      // B3I ref
  EXPECT_DOUBLE_EQ(groupDelay({System::GLO, 1}, code('1', 'C'), tgd, false), 0.0);
}

TEST(SppIono, ModelChoiceAndFrequencyScaling) {
  NavData nav;
  nav.gps_iono.alpha = {1.1180e-08, 1.4900e-08, -5.9600e-08, -5.9600e-08};
  nav.gps_iono.beta = {8.8060e+04, 1.6380e+04, -1.9660e+05, -1.3110e+05};
  nav.gps_iono.valid = true;
  const GpsTime t = GpsTime::fromCalendar({2005, 4, 2, 4, 0, 0.0});
  const Geodetic rx{35.16 * kDeg, 139.61 * kDeg, 70.0};
  const AzEl ae{60 * kDeg, 30 * kDeg};
  double var = 0;
  const double l1 = ionoDelay(nav, {System::GPS, 1}, 1575.42e6, t, rx, ae, var);
  EXPECT_DOUBLE_EQ(l1, klobucharDelay(nav.gps_iono, t, rx, ae));
  EXPECT_NEAR(var, 0.25 * l1 * l1, 1e-12);
  const double l2 = ionoDelay(nav, {System::GPS, 1}, 1227.60e6, t, rx, ae, var);
  EXPECT_NEAR(l2 / l1, std::pow(1575.42 / 1227.60, 2.0), 1e-12);
  // BeiDou without BDS coefficients: the GPS model scaled to B1I.
  const double b1 = ionoDelay(nav, {System::BDS, 9}, 1561.098e6, t, rx, ae, var);
  EXPECT_NEAR(b1 / l1, std::pow(1575.42 / 1561.098, 2.0), 1e-12);
  // With BDS coefficients, BeiDou uses its own model.
  nav.bds_iono = nav.gps_iono;
  const double b1b = ionoDelay(nav, {System::BDS, 9}, 1561.098e6, t, rx, ae, var);
  EXPECT_DOUBLE_EQ(b1b, klobucharDelayBds(nav.bds_iono, t, rx, ae));
  // No model at all: zero delay, large variance.
  NavData none;
  EXPECT_EQ(ionoDelay(none, {System::GPS, 1}, 1575.42e6, t, rx, ae, var), 0.0);
  EXPECT_NEAR(var, 25.0, 1e-12);
}

TEST(SppTropo, VarianceGrowsTowardsHorizon) {
  EXPECT_NEAR(tropoVariance(kPi / 2), std::pow(0.3 / 1.1, 2.0), 1e-12);
  EXPECT_GT(tropoVariance(5 * kDeg), tropoVariance(30 * kDeg));
}
