// Distribution functions against printed tables (Abramowitz & Stegun 26.2, 26.4).
#include <cmath>

#include <gtest/gtest.h>

#include "common/statistics.h"

using namespace canyon;

TEST(Statistics, ChiSquareQuantilesMatchTables) {
  EXPECT_NEAR(chiSquareQuantile(0.999, 1), 10.828, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.999, 5), 20.515, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 10), 18.307, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 3), 11.345, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.999, 30), 59.703, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.5, 2), 2.0 * std::log(2.0), 1e-9);
  EXPECT_NEAR(chiSquareCdf(chiSquareQuantile(0.9, 7), 7), 0.9, 1e-10);
  EXPECT_NEAR(chiSquareCdf(2.0, 2), 1.0 - std::exp(-1.0), 1e-12);
}

TEST(Statistics, NormalAndChiSquareQuantiles) {
  EXPECT_NEAR(normalQuantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normalQuantile(1e-6), -4.753424309, 1e-7);
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.841458821, 1e-7);
  EXPECT_NEAR(chiSquareQuantile(0.999, 5), 20.51500566, 1e-6);
  EXPECT_NEAR(chiSquareQuantile(0.95, 10), 18.30703805, 1e-6);
  EXPECT_NEAR(chiSquareQuantile(0.99, 100), 135.8067232, 1e-5);
  EXPECT_NEAR(chiSquareCdf(2.0, 2), 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(chiSquareCdf(30.0, 3), 1.0, 1e-5);
}

