#pragma once
// The simulated stereo pair's mounting on the body and its calib.yaml entries. The cameras are
// pinholes with radial-tangential distortion; the renderer projects through the same
// vision::CameraModel that the front end reads from calib.yaml, so the two cannot disagree.
//
// Mounting: the camera frame c has z along the optical axis, x right, y down. With the body
// x forward, y left, z up, the level camera has R_b_c = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]; it is
// then tilted down by pitch_deg about its x axis. cam0 (left) sits at p_b_c0, cam1 one baseline
// along cam0's +x axis (to the right), with the same orientation and intrinsics.
#include <vector>

#include <Eigen/Core>

#include "common/calibration.h"
#include "sim/scenario.h"

namespace canyon::sim {

/// T_b_c of cam0 (index 0) and cam1 (index 1).
Eigen::Isometry3d cameraPose(const CameraSpec& spec, int index);

/// calib.yaml entries of both cameras.
std::vector<CameraCalibration> stereoCalibration(const CameraSpec& spec);

}  // namespace canyon::sim
