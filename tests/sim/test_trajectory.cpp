#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>

#include "sim/route.h"
#include "sim/scenario.h"
#include "sim/street_grid.h"
#include "sim/trajectory.h"

using namespace canyon::sim;

namespace {

VehicleTrajectory urbanTrajectory(TrajectorySpec* out_spec = nullptr) {
  Scenario s;
  const StreetGrid grid(s.city);
  s.trajectory.waypoints = autoRoute(grid, s.trajectory, s.duration_s);
  if (out_spec) *out_spec = s.trajectory;
  return VehicleTrajectory(s.trajectory);
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double wrap(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }

}  // namespace

TEST(Trajectory, VelocityAndAccelerationAreDerivatives) {
  const VehicleTrajectory traj = urbanTrajectory();
  ASSERT_GT(traj.arrivalTime(), 300.0);
  const double h = 1e-3;
  double max_v = 0, max_a = 0, max_w = 0, max_dw = 0;
  for (double t = 0.05; t < 300.0; t += 0.0731) {
    const BodyState m = traj.at(t - h), c = traj.at(t), p = traj.at(t + h);
    max_v = std::max(max_v, ((p.p_w_b - m.p_w_b) / (2 * h) - c.v_w_b).norm());
    max_a = std::max(max_a, ((p.v_w_b - m.v_w_b) / (2 * h) - c.a_w_b).norm());
    max_w = std::max(max_w, std::abs(wrap(yawOf(p.R_w_b) - yawOf(m.R_w_b)) / (2 * h) - c.w_wb_b.z()));
    max_dw = std::max(max_dw, std::abs((p.w_wb_b.z() - m.w_wb_b.z()) / (2 * h) - c.dw_wb_b.z()));
    EXPECT_NEAR(c.p_w_b.z(), 1.4, 1e-12);
    EXPECT_NEAR(c.R_w_b.determinant(), 1.0, 1e-12);
  }
  EXPECT_LT(max_v, 1e-5) << "velocity vs position";
  EXPECT_LT(max_a, 1e-4) << "acceleration vs velocity";
  EXPECT_LT(max_w, 1e-5) << "yaw rate vs attitude";
  EXPECT_LT(max_dw, 1e-3) << "angular acceleration vs rate";
}

TEST(Trajectory, AccelerationIsContinuousAndWithinLimits) {
  TrajectorySpec spec;
  const VehicleTrajectory traj = urbanTrajectory(&spec);
  BodyState prev = traj.at(0.0);
  double max_jump = 0.0, max_speed = 0.0, max_lat = 0.0, max_long = 0.0;
  for (double t = 0.001; t < 300.0; t += 0.001) {
    const BodyState b = traj.at(t);
    max_jump = std::max(max_jump, (b.a_w_b - prev.a_w_b).norm());
    const double v = b.v_w_b.norm();
    max_speed = std::max(max_speed, v);
    const Eigen::Vector3d fwd = b.R_w_b.col(0), left = b.R_w_b.col(1);
    max_lat = std::max(max_lat, std::abs(b.a_w_b.dot(left)));
    max_long = std::max(max_long, std::abs(b.a_w_b.dot(fwd)));
    if (v > 0.1) {
      EXPECT_GT(b.v_w_b.normalized().dot(fwd), 1.0 - 1e-9) << "heading follows the velocity at " << t;
    }
    prev = b;
  }
  EXPECT_LT(max_jump, 0.02) << "acceleration jumps (jerk above 20 m/s^3)";
  EXPECT_LE(max_speed, spec.cruise_speed_mps + 1e-9);
  EXPECT_LE(max_long, spec.max_accel_mps2 + 1e-9);
  EXPECT_LE(max_lat, spec.max_lateral_accel_mps2 + 1e-6);
  EXPECT_GT(max_lat, 0.5 * spec.max_lateral_accel_mps2) << "the route has turns";
}

TEST(Trajectory, StandsAtTheStartAndAtStops) {
  TrajectorySpec spec;
  const VehicleTrajectory traj = urbanTrajectory(&spec);
  for (double t = 0.0; t < spec.start_still_s; t += 0.5) EXPECT_EQ(traj.at(t).v_w_b.norm(), 0.0);
  EXPECT_GT(traj.at(spec.start_still_s + 3.0).v_w_b.norm(), 0.1);
  // Standing time over the run: the start plus the stops passed.
  int stops_passed = 0;
  double standing = 0.0;
  for (const Waypoint& w : spec.waypoints) stops_passed += w.stop_s > 0;
  for (double t = 0.0; t < traj.arrivalTime(); t += 0.01) standing += traj.at(t).v_w_b.norm() == 0.0 ? 0.01 : 0.0;
  EXPECT_NEAR(standing, spec.start_still_s + stops_passed * spec.stop_duration_s, 0.05);
  // After arrival it stays at the last waypoint.
  const BodyState end = traj.at(traj.arrivalTime() + 100.0);
  EXPECT_NEAR(end.p_w_b.x(), spec.waypoints.back().e_m, 1e-6);
  EXPECT_NEAR(end.p_w_b.y(), spec.waypoints.back().n_m, 1e-6);
  EXPECT_EQ(end.v_w_b.norm(), 0.0);
}

TEST(Trajectory, TurnsJoinTheNextStreet) {
  // An L-shaped drive: after the corner the path runs along the outgoing line exactly.
  TrajectorySpec spec;
  spec.waypoints = {{0, 0, 0}, {100, 0, 0}, {100, 80, 0}};
  const VehicleTrajectory traj(spec);
  const double L = traj.path().length();
  const PathPoint end = traj.path().at(L);
  EXPECT_NEAR(end.p.x(), 100.0, 1e-6);
  EXPECT_NEAR(end.p.y(), 80.0, 1e-6);
  EXPECT_NEAR(end.heading, 3.14159265358979323846 / 2, 1e-9);
  const PathPoint mid = traj.path().at(L - 20.0);
  EXPECT_NEAR(mid.p.x(), 100.0, 1e-6);
  ASSERT_EQ(traj.path().turns().size(), 1u);
  const double d = PlanarPath::tangentLength(3.14159265358979323846 / 2, 9.0, 6.0);
  EXPECT_NEAR(d, 9.0 + 3.0, 0.2);  // about R plus half the ramp
  EXPECT_NEAR(traj.path().turns()[0].s0, 100.0 - d, 1e-9);
}

TEST(Trajectory, ImpossibleGeometryIsAnError) {
  TrajectorySpec spec;
  spec.waypoints = {{0, 0, 0}, {5, 0, 0}, {5, 5, 0}};  // far too tight for a 9 m turn
  EXPECT_THROW(VehicleTrajectory{spec}, std::invalid_argument);
  spec.waypoints = {{0, 0, 0}, {50, 0, 0}, {0, 0, 0}};  // U-turn
  EXPECT_THROW(VehicleTrajectory{spec}, std::invalid_argument);
}
