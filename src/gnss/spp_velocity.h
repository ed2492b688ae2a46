#pragma once
// Receiver velocity and clock drift from Doppler, by weighted least squares on range rates.
//
// Model (m/s, ECEF; u from receiver to satellite; RINEX Doppler is positive when approaching):
//   rr_i = -lambda_i D_i = geometricRangeRate(s_i, v_s_i, p, v) + c ddt_r - c ddt_s_i + e_i
// with geometricRangeRate from atmosphere.h (Sagnac rate included). The model is linear in
// x = [v (3), c ddt_r]; H_i = [-u_x - w y_s / c, -u_y + w x_s / c, -u_z, 1]. One clock drift
// is common to all systems (one oscillator). Outliers: the chi-square FDE of spp_wls.h.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gnss/satellite_id.h"

namespace canyon::gnss {

struct RangeRateMeasurement {
  SatId sat;
  Eigen::Vector3d sat_pos = Eigen::Vector3d::Zero();  ///< ECEF at transmission, m
  Eigen::Vector3d sat_vel = Eigen::Vector3d::Zero();  ///< ECEF, m/s
  double sat_clock_drift = 0.0;  ///< s/s
  double range_rate_mps = 0.0;   ///< measured, -lambda * Doppler, m/s
  double variance = 0.01;        ///< (m/s)^2
};

struct VelocityOptions {
  bool fde = true;            ///< chi-square test and leave-one-out exclusion
  double pfa = 1e-3;          ///< false-alarm probability
  int max_exclusions = 3;     ///< at most this many range rates excluded
};

struct VelocityResult {
  bool valid = false;
  std::string reason;
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();   ///< ECEF, m/s
  double clock_drift_mps = 0.0;                    ///< c * receiver clock drift, m/s
  Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();   ///< [v, c ddt_r], (m/s)^2
  std::vector<double> residual_mps;                ///< every input measurement
  std::vector<bool> used;
  int num_used = 0;
  int dof = 0;
  double chi2 = 0.0;
  bool consistent = false;
};

/// Solves velocity and clock drift at the receiver position rx_pos (ECEF). Needs >= 4 range rates.
VelocityResult solveVelocity(const std::vector<RangeRateMeasurement>& meas,
                             const Eigen::Vector3d& rx_pos, const VelocityOptions& opt);

}  // namespace canyon::gnss
