#pragma once
// calib.yaml of a dataset folder:
//   cameras:
//     - name: cam0
//       width: 752
//       height: 480
//       model: pinhole
//       distortion: radtan          # or equidistant
//       intrinsics: [fx, fy, cx, cy]
//       distortion_coeffs: [k1, k2, p1, p2]
//       T_b_c: [16 numbers, row-major 4x4]
//       rate_hz: 10
//       time_offset_s: 0
//   imu: {rate_hz: 200, gyro_noise_density: .., gyro_random_walk: .., accel_noise_density: .., accel_random_walk: ..}
//   gnss: {lever_arm_b: [x, y, z]}
// Missing or malformed entries throw InputError naming the file and key.
#include <string>

#include "common/calibration.h"

namespace canyon::config {

Calibration readCalibration(const std::string& path);
Calibration parseCalibration(const std::string& yaml_text, const std::string& name);
void writeCalibration(const std::string& path, const Calibration& c);
std::string formatCalibration(const Calibration& c);

}  // namespace canyon::config
