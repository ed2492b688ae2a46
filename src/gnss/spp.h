#pragma once
// Single-point positioning: weighted least squares on pseudoranges with one receiver clock per
// system, elevation and C/N0 masks and weights, RAIM fault detection and exclusion, DOPs; and
// velocity plus clock drift from Doppler.
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gnss/ephemeris.h"
#include "gnss/observation.h"

namespace canyon::gnss {

struct SppOptions {
  double elevation_mask_deg = 10.0;  ///< deg; satellites below are not used
  double cn0_mask_dbhz = 0.0;        ///< dB-Hz; 0 disables the mask
  unsigned systems_mask = 0x7F;      ///< bit systemIndex(s) set: system s is used
  bool use_iono = true;              ///< Klobuchar (or iono-free if dual frequency is chosen)
  bool use_tropo = true;             ///< Saastamoinen + Niell
  bool raim_fde = true;              ///< chi-square test and exclusion of the worst satellite
  double raim_pfa = 1e-3;            ///< false alarm probability for the chi-square test
  int raim_max_exclusions = 3;       ///< satellites RAIM may exclude per epoch
  double sigma_code_m = 0.3;         ///< zenith code sigma (a), m: var = a^2 + a^2/sin^2(el)
  bool cn0_weighting = true;         ///< scale the variance by 10^((cn0_ref - cn0)/10)
  double cn0_ref_dbhz = 45.0;        ///< reference C/N0 for the weighting
  double max_gdop = 30.0;            ///< epochs with a larger GDOP are reported invalid
  bool doppler_velocity = true;      ///< solve velocity and clock drift from Doppler
};

/// Per-satellite outcome of one SPP epoch.
struct SppSatellite {
  SatId sat;
  double az = 0, el = 0;       ///< rad
  double residual_m = 0;       ///< post-fit code residual, m
  double cn0_dbhz = 0;
  bool used = false;
  bool excluded_by_raim = false;
};

struct SppSolution {
  GpsTime time;
  bool valid = false;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< ECEF, m
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< ECEF, m/s (zero if no velocity)
  bool has_velocity = false;
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();  ///< ECEF, m^2
  std::array<double, kNumSystems> clock_m{};  ///< receiver clock per system, m
  bool clock_valid[kNumSystems] = {};
  double clock_drift_mps = 0.0;
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0;
  int num_used = 0;
  int num_excluded = 0;
  std::vector<SppSatellite> sats;
  std::string reason;  ///< why invalid, if so
};

/// Solves one epoch. `prior` is an a-priori position (e.g. last solution or header position);
/// the iteration also starts from the Earth centre when it is absent.
SppSolution solveSpp(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                     const std::optional<Eigen::Vector3d>& prior = std::nullopt);

}  // namespace canyon::gnss
