#include <gtest/gtest.h>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"

using namespace canyon;

TEST(Calibration, RoundTrip) {
  Calibration c;
  CameraCalibration cam;
  cam.fx = 460.1;
  cam.fy = 459.9;
  cam.cx = 376.0;
  cam.cy = 240.5;
  cam.dist = {-0.28, 0.07, 1e-4, -2e-5};
  cam.T_b_c.translation() = Eigen::Vector3d(0.1, -0.05, 0.02);
  c.cameras = {cam, cam};
  c.cameras[1].name = "cam1";
  c.cameras[1].T_b_c.translation().x() = 0.2;
  c.imu.gyro_noise_density = 1.7e-4;
  c.imu.gyro_random_walk = 2e-5;
  c.imu.accel_noise_density = 2e-3;
  c.imu.accel_random_walk = 3e-3;
  c.lever_arm_b = {0.3, 0.0, 1.2};
  const Calibration r = config::parseCalibration(config::formatCalibration(c), "mem");
  ASSERT_EQ(r.cameras.size(), 2u);
  EXPECT_EQ(r.cameras[1].name, "cam1");
  EXPECT_DOUBLE_EQ(r.cameras[0].fx, 460.1);
  EXPECT_EQ(r.cameras[0].dist, cam.dist);
  EXPECT_TRUE(r.cameras[1].T_b_c.isApprox(c.cameras[1].T_b_c));
  EXPECT_DOUBLE_EQ(r.imu.accel_random_walk, 3e-3);
  EXPECT_TRUE(r.lever_arm_b.isApprox(c.lever_arm_b));
}

TEST(Calibration, ErrorsNameTheKey) {
  try {
    config::parseCalibration("cameras:\n  - width: 10\n    height: 10\n", "c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics"), std::string::npos);
    EXPECT_EQ(e.file(), "c.yaml");
  }
  EXPECT_THROW(config::parseCalibration("gnss:\n  lever_arm_b: [1, 2]\n", "c.yaml"), InputError);
  EXPECT_THROW(config::parseCalibration("[1, 2", "c.yaml"), InputError);
  EXPECT_THROW(config::parseCalibration("imu:\n  rate_hz: fast\n  gyro_noise_density: 1\n", "c.yaml"), InputError);
}
