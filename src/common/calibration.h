#pragma once
// Sensor calibration of a platform, as stored in a dataset's calib.yaml (read and written by
// config/calibration_yaml.h). Body frame b = IMU frame. T_b_c maps points from camera c to body.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace canyon {

struct CameraCalibration {
  std::string name = "cam0";
  int width = 752, height = 480;       ///< pixels
  std::string model = "pinhole";       ///< projection model
  std::string distortion = "radtan";   ///< radtan: k1 k2 p1 p2 [k3]; equidistant: k1 k2 k3 k4
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pixels
  std::vector<double> dist;            ///< distortion coefficients
  Eigen::Isometry3d T_b_c = Eigen::Isometry3d::Identity();
  double rate_hz = 10.0;
  double time_offset_s = 0.0;          ///< t_imu = t_cam + offset
};

struct ImuCalibration {
  double rate_hz = 200.0;
  double gyro_noise_density = 0.0;    ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 0.0;      ///< rad/s^2/sqrt(Hz)
  double accel_noise_density = 0.0;   ///< m/s^2/sqrt(Hz)
  double accel_random_walk = 0.0;     ///< m/s^3/sqrt(Hz)
};

struct Calibration {
  std::vector<CameraCalibration> cameras;
  ImuCalibration imu;
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();  ///< GNSS antenna phase centre in body, m
};

}  // namespace canyon
