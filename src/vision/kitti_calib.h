#pragma once
// KITTI odometry calib.txt: lines "P0: 12 numbers" .. "P3:", "Tr:" (3x4, row-major). The grey
// cameras are P0 (left) and P1 (right) of the rectified pair: P_i = K [I | t_i] with
// t_i = (-fx b_i, 0, 0) for a camera b_i metres to the right of cam0, so the baseline is
// b = -P1(0,3) / P1(0,0). The images are rectified: no distortion.
#include <string>

#include "common/calibration.h"

namespace canyon::vision {

struct KittiStereoCalibration {
  CameraCalibration left;   ///< cam0; body frame = cam0 (T_b_c identity)
  CameraCalibration right;  ///< cam1; T_b_c translation (baseline, 0, 0)
  double baseline_m = 0.0;
};

/// Reads P0/P1 of a KITTI calib.txt; width/height are not in the file and are set from the
/// arguments. Throws InputError naming the file (and line) when P0/P1 are missing or malformed,
/// or the baseline is not positive.
KittiStereoCalibration readKittiCalibration(const std::string& path, int width, int height);
KittiStereoCalibration parseKittiCalibration(const std::string& text, const std::string& name,
                                             int width, int height);

}  // namespace canyon::vision
