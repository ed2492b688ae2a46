#include "pipeline/solve_config.h"

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "gnss/satellite_id.h"

namespace canyon::pipeline {

void SolveConfig::bind(config::Registry& r) {
  r.add("mode", mode, "processing mode", {"spp", "rtk", "rtk-ins", "rtk-ins-vision"});
  r.add("preset", preset, "platform preset applied before the file and flags", presetNames());
  r.add("input.rover", input.rover, "rover RINEX observation file");
  r.add("input.base", input.base, "base RINEX observation file (rtk modes)");
  r.add("input.nav", input.nav, "RINEX navigation files, comma separated");
  r.add("input.base_pos", input.base_pos, "base ECEF X,Y,Z in m; empty: base header position");
  r.add("input.imu", input.imu, "IMU CSV file (EuRoC column order)");
  r.add("input.imu_format", input.imu_format, "IMU CSV layout preset", {"euroc", "vn310", "vn310-compensated"});
  r.add("input.calib", input.calib, "calib.yaml: GNSS lever arm and IMU noise (rtk-ins)");
  r.add("input.camera", input.camera, "stereo image folder with calib.yaml");
  r.add("input.dataset", input.dataset, "dataset folder (sets all inputs)");
  r.add("gnss.systems", systems, "constellations to use, letters G,R,E,C,J; empty: all present");
  r.add("gnss.elevation_mask_deg", elevation_mask_deg, "deg", "elevation mask");
  r.add("gnss.stochastic", stochastic, "observation weighting model", {"elevation", "cmp"});
  r.add("gnss.cmp_formula", cmp_formula, "CMP variance formula", {"rms", "paper"});
  r.add("gnss.pair_tolerance_s", pair_tolerance_s, "s", "rover/base epoch pairing tolerance");
  r.add("vision.detector", detector, "dynamic-object detector: none, oracle or a model path");
  r.add("motion.max_speed_mps", max_speed_mps, "m/s", "plausibility bound on the receiver speed");
  r.add("output.rate_hz", output_rate_hz, "Hz", "fused modes: output rate, 0 = each GNSS epoch");
  r.add("input.strict", strict, "treat every warning about damaged input as an error");
  r.add("spp.cn0_mask_dbhz", spp.cn0_mask_dbhz, "dB-Hz", "C/N0 mask, 0 disables");
  r.add("spp.use_iono", spp.use_iono, "apply the broadcast (Klobuchar) ionosphere model");
  r.add("spp.use_tropo", spp.use_tropo, "apply the Saastamoinen troposphere with Niell mapping");
  r.add("spp.raim_fde", spp.raim_fde, "RAIM fault detection and exclusion");
  r.add("spp.raim_pfa", spp.raim_pfa, "", "RAIM chi-square false-alarm probability");
  r.add("spp.raim_max_exclusions", spp.raim_max_exclusions, "", "satellites RAIM may exclude per epoch");
  r.add("spp.sigma_code_m", spp.sigma_code_m, "m", "code sigma a: var = a^2 + a^2/sin^2(el)");
  r.add("spp.cn0_weighting", spp.cn0_weighting, "scale code variance by C/N0");
  r.add("spp.cn0_ref_dbhz", spp.cn0_ref_dbhz, "dB-Hz", "reference C/N0 of the weighting");
  r.add("spp.max_gdop", spp.max_gdop, "", "epochs with a larger GDOP are invalid");
  r.add("spp.humidity", spp.humidity, "", "relative humidity of the standard atmosphere, 0..1");
  r.add("spp.reject_inconsistent", spp.reject_inconsistent, "invalid if the chi-square test fails after FDE");
  r.add("spp.robust", spp.robust, "IGG-III re-weighting of standardised code residuals");
  r.add("spp.robust_k0", spp.robust_k0, "sigma", "IGG-III: full weight below");
  r.add("spp.robust_k1", spp.robust_k1, "sigma", "IGG-III: rejected above");
  r.add("spp.robust_negative_factor", spp.robust_negative_factor, "", "k0, k1 scale for negative residuals");
  r.add("spp.consensus", spp.consensus, "start the robust fit from an MSAC consensus subset");
  r.add("spp.consensus_threshold", spp.consensus_threshold, "sigma", "MSAC inlier bound");
  r.add("spp.sigma_code_bias_m", spp.sigma_code_bias_m, "m", "code bias sigma added to every pseudorange");
  r.add("spp.cn0_weight_slope_db", spp.cn0_weight_slope_db, "dB", "dB per decade of variance in the C/N0 factor");
  r.add("spp.two_sided", spp.two_sided, "different C/N0 weighting of negative residuals");
  r.add("spp.cn0_negative_slope_db", spp.cn0_negative_slope_db, "dB", "C/N0 slope for negative residuals, <= 0 off");
  r.add("spp.max_position_sigma_m", spp.max_position_sigma_m, "m", "invalid if sqrt(trace(P)) is larger, 0 off");
  r.add("spp.min_height_m", spp.min_height_m, "m", "lowest plausible ellipsoidal height");
  r.add("spp.max_height_m", spp.max_height_m, "m", "highest plausible ellipsoidal height");
  r.add("spp.sigma_doppler_mps", spp.sigma_doppler_mps, "m/s", "zenith range-rate sigma");
  r.add("spp.max_iterations", spp.max_iterations, "", "Gauss-Newton iterations per fit");
  r.add("spp.track_isb", spp.track_isb, "constrain inter-system clock offsets to their running median");
  r.add("spp.isb_sigma_m", spp.isb_sigma_m, "m", "sigma of the inter-system clock constraint");
  r.add("spp.isb_window", spp.isb_window, "epochs", "running-median window of the inter-system offsets");
  r.add("spp.isb_min_samples", spp.isb_min_samples, "epochs", "epochs before the constraint applies");
  r.add("spp.doppler_velocity", spp.doppler_velocity, "solve velocity and clock drift from Doppler");
  r.add("spp.doppler_filter", spp_doppler_filter, "spp mode: carry the position with Doppler, gate outlier fixes");
  r.add("spp.filter_velocity_noise", spp_filter.velocity_noise_mps2, "m^2/s^3", "velocity model error of the filter");
  r.add("spp.filter_outlier_pfa", spp_filter.outlier_pfa, "", "false-alarm probability of the innovation gate");
  r.add("spp.filter_max_coast_s", spp_filter.max_coast_s, "s", "longest run of gated fixes before a restart");
  r.add("spp.filter_reset_sigma_m", spp_filter.reset_sigma_m, "m", "restart when the filter sigma exceeds this");
  r.add("rtk.spp_screen", rtk_spp_screen, "use the robust SPP's exclusions and weights to screen DD satellites");
  r.add("rtk.window_epochs", rtk.window_epochs, "", "epochs in the sliding window");
  r.add("rtk.solver", rtk.solver, "window solver: dense Levenberg-Marquardt or ceres::Solve", {"dense", "ceres"});
  r.add("rtk.q_horizontal", rtk.q_horizontal, "m^2/s^3", "white-acceleration density, horizontal");
  r.add("rtk.q_vertical", rtk.q_vertical, "m^2/s^3", "white-acceleration density, vertical");
  r.add("rtk.clock_drift_sigma", rtk.clock_drift_sigma, "m/s/sqrt(s)", "receiver clock-drift random walk");
  r.add("rtk.sigma_doppler_mps", rtk.sigma_doppler_mps, "m/s", "zenith Doppler sigma");
  r.add("rtk.max_gap_s", rtk.max_gap_s, "s", "longer gaps restart the window");
  r.add("rtk.reset_distance_m", rtk.reset_distance_m, "m", "a prediction this far from the SPP fix...");
  r.add("rtk.reset_after_s", rtk.reset_after_s, "s", "...for this long restarts the window");
  r.add("rtk.max_age_s", rtk.max_age_s, "s", "oldest usable base epoch");
  r.add("rtk.outlier_sigma", rtk.outlier_sigma, "", "reject DD residuals beyond this many sigma");
  r.add("rtk.innovation_gate_sigma", rtk.innovation_gate_sigma, "", "rtk-ins: drop satellites whose code disagrees with the IMU prediction by this many sigma (0 off)");
  r.add("rtk.doppler_gate_sigma", rtk.doppler_gate_sigma, "", "rtk-ins: drop satellites whose Doppler disagrees with the IMU-predicted velocity by this many sigma (0 off)");
  r.add("rtk.doppler_gate_floor_mps", rtk.doppler_gate_floor_mps, "m/s", "sigma of the predicted velocity in the Doppler gate");
  r.add("rtk.innovation_gate_floor_m", rtk.innovation_gate_floor_m, "m", "least prediction sigma in the innovation gate");
  r.add("rtk.max_outlier_rounds", rtk.max_outlier_rounds, "", "DD observations rejected per epoch at most (one per re-solve)");
  r.add("rtk.bias_monitor", rtk.bias_monitor, "move a window its code of the last seconds calls off (auto: rtk-ins only)", {"auto", "on", "off"});
  r.add("rtk.bias_span_s", rtk.bias.span_s, "s", "seconds of code in that consensus");
  r.add("rtk.bias_min_offset_m", rtk.bias.min_offset_m, "m", "smallest offset from the window acted on");
  r.add("rtk.bias_min_gain", rtk.bias.min_gain, "", "cost drop (squared sigma) needed to call the window off");
  r.add("rtk.bias_max_sigma_m", rtk.bias.max_sigma_m, "m", "largest sigma of that offset acted on");
  r.add("rtk.bias_max_offset_m", rtk.bias.max_offset_m, "m", "a larger consensus is not acted on (wall mirror images)");
  r.add("rtk.bias_decorrelation_m", rtk.bias.decorrelation_m, "m", "code errors decorrelate over this distance between the buffer's ends");
  r.add("rtk.ratio_threshold", rtk.ratio_threshold, "", "ambiguity ratio test threshold");
  r.add("rtk.min_success_rate", rtk.min_success_rate, "", "bootstrapped success rate of a fixed subset");
  r.add("rtk.min_fixed", rtk.min_fixed, "", "fewest ambiguities in a fixed subset");
  r.add("rtk.min_fix_elevation_deg", rtk.min_fix_elevation_deg, "deg", "ambiguities below are dropped first");
  r.add("rtk.glonass_ar", rtk.glonass_ar, "fix GLONASS ambiguities");
  r.add("rtk.fix_and_hold", rtk.fix_and_hold, "hold validated fixes as constraints");
  r.add("rtk.hold_sigma_cyc", rtk.hold_sigma_cyc, "cycles", "sigma of a hold constraint");
  r.add("rtk.validation_sigma", rtk.validation_sigma, "", "fixed phase residual bound, sigma");
  r.add("rtk.max_validation_rounds", rtk.max_validation_rounds, "", "retries after a refused fix, each without the worst ambiguity");
  r.add("rtk.wide_lane_first", rtk.wide_lane_first, "try the wide-lane-first search before the full set");
  r.add("rtk.sigma0_code_m", rtk.stochastic.sigma0_code_m, "m", "zenith code sigma of the stochastic model");
  r.add("rtk.sigma0_phase_m", rtk.stochastic.sigma0_phase_m, "m", "zenith phase sigma of the stochastic model");
  r.add("rtk.cmp_window", rtk.stochastic.cmp_window, "epochs", "CMP running window");
  r.add("ins.lever_arm_b", lever_arm_b, "GNSS antenna in the body frame, x,y,z in m; empty: calib.yaml");
  r.add("ins.init_speed_mps", ins.init_speed_mps, "m/s", "in-motion alignment: heading from GNSS velocity above this");
  r.add("ins.init_tilt_sigma_deg", ins.init_tilt_sigma_deg, "deg", "prior sigma of the initial roll and pitch");
  r.add("ins.anchor_max_age_s", ins.anchor_max_age_s, "s", "tilt from a standstill that ended this recently, carried by the gyros; 0 off");
  r.add("ins.anchor_tilt_sigma_deg", ins.anchor_tilt_sigma_deg, "deg", "prior sigma of roll and pitch carried from the standstill");
  r.add("ins.init_yaw_sigma_deg", ins.init_yaw_sigma_deg, "deg", "prior sigma of the initial yaw");
  r.add("ins.init_gyro_bias_sigma", ins.init_gyro_bias_sigma, "rad/s", "prior sigma of the gyro bias without static alignment");
  r.add("ins.init_static_gyro_bias_sigma", ins.init_static_gyro_bias_sigma, "rad/s", "prior sigma of the gyro bias after static alignment");
  r.add("ins.init_accel_bias_sigma", ins.init_accel_bias_sigma, "m/s^2", "prior sigma of the accelerometer bias");
  r.add("ins.max_accel_bias", ins.max_accel_bias, "m/s^2", "larger accelerometer bias estimates reset the window");
  r.add("ins.max_gyro_bias", ins.max_gyro_bias, "rad/s", "larger gyro bias estimates reset the window");
  r.add("ins.zupt", ins.zupt, "zero-velocity updates when the IMU is stationary and the predicted speed low");
  r.add("ins.zupt_sigma_mps", ins.zupt_sigma_mps, "m/s", "sigma of a zero-velocity update");
  r.add("ins.zupt_max_speed_mps", ins.zupt_max_speed_mps, "m/s", "no zero-velocity update above this predicted speed");
  r.add("ins.standstill_max_speed_mps", ins.standstill_max_speed_mps, "m/s", "a standstill that anchors tilt and gyro bias must be slower than this (GNSS speed)");
  r.add("ins.nhc", ins.nhc, "wheeled vehicle: no sideways or vertical velocity in the body frame (non-holonomic constraint)");
  r.add("ins.nhc_sigma_lateral_mps", ins.nhc_sigma_lateral_mps, "m/s", "sigma of the body-y velocity under the non-holonomic constraint");
  r.add("ins.nhc_sigma_vertical_mps", ins.nhc_sigma_vertical_mps, "m/s", "sigma of the body-z velocity under the non-holonomic constraint");
  r.add("rtk.cmp_weights_phase", rtk.stochastic.cmp_weights_phase, "CMP term also weights the phase");
  r.add("rtk.cn0_weighting", rtk.stochastic.cn0_weighting, "weight by the deficit below the learned LOS C/N0");
  r.add("rtk.cn0_tolerance_db", rtk.stochastic.cn0_tolerance_db, "dB", "code: deficits up to this weigh 1");
  r.add("rtk.cn0_slope_db", rtk.stochastic.cn0_slope_db, "dB", "code variances x 10^((deficit - tolerance)/slope)");
  r.add("rtk.cn0_weights_phase", rtk.stochastic.cn0_weights_phase, "a C/N0 factor also weights the phase");
  r.add("rtk.inertial_cn0_slope_db", rtk.inertial_cn0_slope_db, "dB", "rtk-ins: the code's C/N0 slope in place of rtk.cn0_slope_db (0: that one)");
  r.add("rtk.cn0_phase_tolerance_db", rtk.stochastic.cn0_phase_tolerance_db, "dB", "phase: deficits up to this weigh 1");
  r.add("rtk.cn0_phase_slope_db", rtk.stochastic.cn0_phase_slope_db, "dB", "phase variances x 10^((deficit - tolerance)/slope)");
  r.add("rtk.cn0_rolloff_db", rtk.stochastic.cn0_template.rolloff_db, "dB", "LOS C/N0 loss from zenith to horizon");
  r.add("rtk.cn0_quantile", rtk.stochastic.cn0_template.quantile, "", "quantile of the learned zenith C/N0");
}

void SolveConfig::applyDataset() {
  if (input.dataset.empty()) return;
  const std::string d = input.dataset;
  if (input.rover.empty()) input.rover = d + "/gnss/rover.obs";
  if (input.base.empty()) input.base = d + "/gnss/base.obs";
  if (input.nav.empty()) input.nav = {d + "/gnss/nav.rnx"};
  if (input.imu.empty()) input.imu = d + "/imu0/data.csv";
  if (input.camera.empty()) input.camera = d;
  if (input.calib.empty()) input.calib = d + "/calib.yaml";
}

void SolveConfig::validate() const {
  for (const auto& s : systems)
    if (s.size() != 1 || !gnss::systemFromChar(s[0]))
      throw UsageError(fmt::format("gnss.systems: '{}' is not a system letter (G,R,E,C,J,S,I)", s));
  if (elevation_mask_deg < 0.0 || elevation_mask_deg >= 90.0)
    throw UsageError(fmt::format("gnss.elevation_mask_deg: {} is outside [0, 90)", elevation_mask_deg));
  if (pair_tolerance_s < 0.0) throw UsageError("gnss.pair_tolerance_s must not be negative");
  if (max_speed_mps <= 0.0) throw UsageError("motion.max_speed_mps must be positive");
  if (output_rate_hz < 0.0) throw UsageError("output.rate_hz must not be negative");
  if (spp.raim_pfa <= 0.0 || spp.raim_pfa >= 1.0) throw UsageError("spp.raim_pfa must be in (0, 1)");
  if (spp.sigma_code_m <= 0.0) throw UsageError("spp.sigma_code_m must be positive");
  if (spp.robust_k1 <= spp.robust_k0 || spp.robust_k0 <= 0.0)
    throw UsageError("spp.robust_k0 and spp.robust_k1 must satisfy 0 < k0 < k1");
  if (spp.humidity < 0.0 || spp.humidity > 1.0) throw UsageError("spp.humidity must be in [0, 1]");
  if (spp.isb_sigma_m <= 0.0) throw UsageError("spp.isb_sigma_m must be positive");
  if (spp_filter.outlier_pfa <= 0.0 || spp_filter.outlier_pfa >= 1.0)
    throw UsageError("spp.filter_outlier_pfa must be in (0, 1)");
  if (spp_filter.velocity_noise_mps2 <= 0.0) throw UsageError("spp.filter_velocity_noise must be positive");
  if (spp.isb_window < 1) throw UsageError("spp.isb_window must be at least 1");
  if (spp.max_iterations < 1) throw UsageError("spp.max_iterations must be at least 1");
  const auto& st = rtk.stochastic;
  if (!(st.cn0_slope_db > 0.0)) throw UsageError("rtk.cn0_slope_db must be positive");
  if (!(st.cn0_phase_slope_db > 0.0)) throw UsageError("rtk.cn0_phase_slope_db must be positive");
  if (!(rtk.inertial_cn0_slope_db >= 0.0)) throw UsageError("rtk.inertial_cn0_slope_db must not be negative");
  if (!(st.cn0_tolerance_db >= 0.0)) throw UsageError("rtk.cn0_tolerance_db must not be negative");
  if (!(st.cn0_phase_tolerance_db >= 0.0)) throw UsageError("rtk.cn0_phase_tolerance_db must not be negative");
  if (!(st.cn0_template.quantile > 0.0 && st.cn0_template.quantile < 1.0))
    throw UsageError("rtk.cn0_quantile must be in (0, 1)");
  if (!(st.cn0_template.rolloff_db >= 0.0)) throw UsageError("rtk.cn0_rolloff_db must not be negative");
  const auto& b = rtk.bias;
  if (!(b.span_s > 0.0)) throw UsageError("rtk.bias_span_s must be positive");
  if (!(b.max_sigma_m > 0.0)) throw UsageError("rtk.bias_max_sigma_m must be positive");
  if (!(b.decorrelation_m > 0.0)) throw UsageError("rtk.bias_decorrelation_m must be positive");
  if (!(b.min_offset_m >= 0.0 && b.min_offset_m <= b.max_offset_m))
    throw UsageError("rtk.bias_min_offset_m must lie in [0, rtk.bias_max_offset_m]");
}

unsigned SolveConfig::systemsMask() const {
  if (systems.empty()) return (1u << gnss::kNumSystems) - 1u;
  unsigned m = 0;
  for (const auto& s : systems)
    if (auto sy = gnss::systemFromChar(s[0])) m |= 1u << gnss::systemIndex(*sy);
  return m;
}

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names{"vehicle", "pedestrian", "static"};
  return names;
}

std::vector<std::string> presetAssignments(const std::string& name) {
  // Motion bounds differ per platform; later modes add their motion-model noise here.
  if (name == "vehicle") return {"motion.max_speed_mps=70", "rtk.q_horizontal=4", "rtk.q_vertical=0.5"};
  if (name == "pedestrian") return {"motion.max_speed_mps=8", "rtk.q_horizontal=1", "rtk.q_vertical=0.1"};
  if (name == "static") return {"motion.max_speed_mps=1", "rtk.q_horizontal=1e-6", "rtk.q_vertical=1e-6"};
  throw UsageError(fmt::format("unknown preset '{}' (vehicle, pedestrian, static)", name));
}

}  // namespace canyon::pipeline
