// Truth moved to a lever arm: the antenna of a rotated body.
#include <cmath>

#include <gtest/gtest.h>

#include "common/geodesy.h"
#include "eval/matching.h"

using namespace canyon;

TEST(LeverArm, MovesTruthByTheRotatedOffset) {
  SolutionEpoch t;
  const Geodetic g{0.4, 2.0, 10.0};
  t.pos = geodeticToEcef(g);
  // Body yawed 90 deg left: body x points north. An antenna 1 m ahead, 0.5 m up.
  t.q_enu_body = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  t.has_attitude = true;
  std::vector<SolutionEpoch> truth{t};
  moveTruthToLeverArm(truth, Eigen::Vector3d(1.0, 0.0, 0.5));
  const Eigen::Vector3d enu = rotEcefToEnu(g.lat, g.lon) * (truth[0].pos - t.pos);
  EXPECT_NEAR(enu.x(), 0.0, 1e-9);
  EXPECT_NEAR(enu.y(), 1.0, 1e-9);
  EXPECT_NEAR(enu.z(), 0.5, 1e-9);
}

TEST(LeverArm, RefusesTruthWithoutAttitude) {
  std::vector<SolutionEpoch> truth(1);
  truth[0].pos = geodeticToEcef({0.4, 2.0, 10.0});
  EXPECT_THROW(moveTruthToLeverArm(truth, Eigen::Vector3d(0, 0, 1)), std::invalid_argument);
}
