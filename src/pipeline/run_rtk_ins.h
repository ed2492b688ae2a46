#pragma once
// Causal tightly coupled RTK/INS (--mode rtk-ins) over the rover epochs, in the RTK sliding window
// with IMU states (estimator/rtk_estimator.h, estimator/inertial_model.h).
//
// Inputs: the GNSS inputs of rtk, IMU samples (input.imu, CSV preset input.imu_format) and
// calib.yaml (input.calib; --dataset sets both) for the antenna lever arm and the IMU noise
// densities and random walks; ins.lever_arm_b overrides the lever arm.
// Per rover epoch: SPP, base pairing, then RtkEstimator::process at the true reception time;
// without a base pair or an SPP solution, a state on the IMU alone (Q = 7). Rover epochs missing
// from the file (a gap longer than 1.5 nominal intervals) are bridged by IMU-only states at the
// nominal GNSS interval. Until the in-motion alignment (speed above ins.init_speed_mps) the window
// runs as rtk, and its epochs are written as rtk writes them (antenna position).
// Output: one line per GNSS epoch (IMU position, velocity and attitude once aligned); with
// output.rate_hz = N also lines on the N Hz grid between epochs, mechanized forward from the
// latest window state (causal), flagged with that state's quality.
#include "imu/imu_sample.h"
#include "common/calibration.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_stats.h"
#include "pipeline/solve_config.h"
#include "solution/writers.h"

namespace canyon::pipeline {

struct InsInputs {
  imu::ImuSamples samples;
  Calibration calib;
  bool have_calib = false;
};

/// Throws UsageError without --imu, InputError for unusable files.
InsInputs loadInsInputs(const SolveConfig& cfg, Diagnostics& diag);

/// The inertial options: configuration, calib.yaml's lever arm and noise, ins.lever_arm_b.
estimator::InertialOptions inertialOptionsFor(const SolveConfig& cfg, const InsInputs& ins);

RunStats runRtkIns(const SolveConfig& cfg, const GnssInputs& in, const InsInputs& ins, SolutionWriter& out);

}  // namespace canyon::pipeline
