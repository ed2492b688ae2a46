#pragma once
// The effective configuration of `canyon solve`: every key with its default, unit and meaning.
// Precedence (lowest first): built-in defaults, --preset, --config FILE.yaml, --set, flags.
#include <string>
#include <vector>

#include "config/registry.h"
#include "estimator/inertial_model.h"
#include "estimator/rtk_estimator.h"
#include "gnss/spp.h"
#include "gnss/spp_filter.h"

namespace canyon::pipeline {

struct InputOptions {
  std::string rover;              ///< rover RINEX observations
  std::string base;               ///< base RINEX observations (rtk modes)
  std::vector<std::string> nav;   ///< RINEX navigation files
  std::string base_pos;           ///< "X,Y,Z" ECEF m; empty: base header APPROX POSITION
  std::string imu;                ///< IMU CSV (EuRoC columns)
  std::string imu_format = "euroc";  ///< IMU CSV preset (imu/imu_csv_format.h)
  std::string calib;              ///< calib.yaml (lever arm, IMU noise); --dataset sets it
  std::string camera;             ///< stereo image folder
  std::string dataset;            ///< dataset folder; sets the others
};

struct SolveConfig {
  std::string mode = "spp";        ///< spp | rtk | rtk-ins | rtk-ins-vision
  std::string preset = "vehicle";  ///< vehicle | pedestrian | static
  InputOptions input;
  std::vector<std::string> systems;  ///< letters G,R,E,C,J; empty: all present in the data
  double elevation_mask_deg = 10.0;
  std::string stochastic = "elevation";  ///< elevation | cmp
  std::string cmp_formula = "rms";       ///< rms (ours) | paper (as printed in Li et al. 2025)
  std::string detector = "none";
  double max_speed_mps = 70.0;   ///< plausibility bound on the receiver speed
  double output_rate_hz = 0.0;   ///< fused modes: 0 = one line per GNSS epoch
  double pair_tolerance_s = 0.005;  ///< rover/base epoch pairing tolerance
  bool strict = false;
  gnss::SppOptions spp;
  bool spp_doppler_filter = true;  ///< spp mode: Doppler-aided position filter (spp_filter.h)
  gnss::SppFilterOptions spp_filter;
  estimator::RtkOptions rtk;
  bool rtk_spp_screen = true;  ///< rtk modes: leave out / down-weight what the robust SPP rejected
  estimator::InertialOptions ins;  ///< rtk-ins; lever arm and IMU noise come from calib.yaml
  std::string lever_arm_b;         ///< "x,y,z" m in the body frame; empty: calib.yaml

  /// Binds every field to its key in `r`. The config must outlive the registry.
  void bind(config::Registry& r);
  /// Throws UsageError naming the key of the first inconsistent value.
  /// Fills the inputs not given explicitly from input.dataset (layout in docs/cli.md).
  void applyDataset();
  void validate() const;
  /// Bitmask of systems (bit systemIndex) from `systems`; all bits when empty.
  unsigned systemsMask() const;
};

/// Known preset names and the assignments each applies ("key=value").
const std::vector<std::string>& presetNames();
std::vector<std::string> presetAssignments(const std::string& name);  ///< throws UsageError if unknown

}  // namespace canyon::pipeline
