#pragma once
// Single-point positioning: weighted least squares on pseudoranges with one receiver clock per
// system, elevation and C/N0 masks and weights, robust estimation for urban canyons, RAIM
// fault detection and exclusion, DOPs; and velocity plus clock drift from Doppler.
//
// Per satellite (spp_range_model.h): one code per system (GPS/QZS L1 C/A, GAL E1, BDS B1I then
// B1C, GLO G1), transmission time iterated on the satellite clock, broadcast satellite state,
// group delay for that signal, Klobuchar ionosphere scaled to the carrier, Saastamoinen + Niell
// troposphere, Sagnac-corrected range. The position/clock core is solveWls() (spp_wls.h), the
// velocity core solveVelocity() (spp_velocity.h).
//
// Estimation per epoch (solveWls): MSAC consensus start -> IGG-III re-weighting of
// standardised residuals (thresholds doubled for negative residuals) -> chi-square FDE ->
// GDOP check; then height window, optional sigma gate and chi-square gate.
//
// A-priori variance of a pseudorange, m^2 (two-sided when two_sided is set):
//   F_sys^2 (a^2 + a^2 / sin^2 el) * 10^((cn0_ref - cn0) / s)     [a = sigma_code_m; F_GLO 1.5,
//   + code bias sigma^2 + ephemeris/clock variance                 F_SBS 3, others 1;
//   + (0.5 I)^2 + (0.3 / (sin el + 0.1))^2                         C/N0 factor if enabled]
// with s = cn0_weight_slope_db for positive residuals (pseudorange longer than the model) and
// s = cn0_negative_slope_db for negative ones. On the Hong Kong u-blox data the errors of
// signals below ~30 dB-Hz are mostly large and positive (NLOS: median +12..+26 m, fewer than
// 6 % below -10 m) while the negative side stays near the LOS spread for every C/N0 (see
// docs in spp.cpp); hence a steep factor for the positive side only.
// Doppler: sigma_doppler_mps^2 (1 + 1 / sin^2 el) * 10^((cn0_ref - cn0) / 10).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gnss/ephemeris.h"
#include "gnss/observation.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss {

struct SppOptions {
  double elevation_mask_deg = 10.0;  ///< deg; satellites below are not used
  double cn0_mask_dbhz = 0.0;        ///< dB-Hz; 0 disables the mask
  unsigned systems_mask = 0x7F;      ///< bit systemIndex(s) set: system s is used
  bool use_iono = true;              ///< Klobuchar (GPS or BDS coefficients)
  bool use_tropo = true;             ///< Saastamoinen + Niell
  double humidity = 0.7;             ///< relative humidity of the standard atmosphere, 0..1
  bool raim_fde = true;              ///< chi-square test and exclusion of the worst satellite
  double raim_pfa = 1e-3;            ///< false alarm probability for the chi-square test
  int raim_max_exclusions = 3;       ///< satellites RAIM may exclude per epoch
  bool reject_inconsistent = false;  ///< invalid if the chi-square test still fails after FDE
  bool robust = true;                ///< IGG-III re-weighting of standardised code residuals
  double robust_k0 = 2.0;            ///< |standardised residual| below: full weight
  double robust_k1 = 5.0;            ///< above: rejected; between: IGG-III taper
  double robust_negative_factor = 2.0;  ///< k0, k1 scale for negative residuals (NLOS is +)
  bool consensus = true;             ///< robust fit starts from an MSAC consensus subset
  double consensus_threshold = 4.0;  ///< inlier |residual| / sigma in the consensus score
  double sigma_code_m = 0.3;         ///< zenith code sigma (a), m: var = a^2 + a^2/sin^2(el)
  double sigma_code_bias_m = 0.3;    ///< code bias sigma added to every pseudorange, m
  bool cn0_weighting = true;         ///< scale the variance by 10^((cn0_ref - cn0)/slope)
  double cn0_ref_dbhz = 45.0;        ///< reference C/N0 for the weighting
  double cn0_weight_slope_db = 5.0;  ///< dB per decade of variance in the C/N0 factor
  /// Two-sided code error model: the C/N0 factor above applies to positive residuals
  /// (pseudorange longer than the model); negative residuals use cn0_negative_slope_db
  /// (<= 0: no C/N0 factor). Weak signals are mostly NLOS or multipath: too long, seldom short.
  bool two_sided = true;
  double cn0_negative_slope_db = 10.0;
  double max_gdop = 30.0;            ///< epochs with a larger GDOP are reported invalid
  double max_position_sigma_m = 0.0; ///< invalid if sqrt(trace(pos_cov)) is larger; 0: off
  double min_height_m = -1000.0;     ///< ellipsoidal height sanity window, m
  double max_height_m = 20000.0;
  bool doppler_velocity = true;      ///< solve velocity and clock drift from Doppler
  double sigma_doppler_mps = 0.1;    ///< zenith range-rate sigma, m/s
  double max_speed_mps = 600.0;      ///< larger speeds are implausible: velocity dropped
  int max_iterations = 15;           ///< Gauss-Newton iterations per fit
  // Used by SppSequence only:
  bool track_isb = true;             ///< constrain inter-system clock offsets to their median
  double isb_sigma_m = 1.0;          ///< sigma of that soft constraint, m
  int isb_window = 300;              ///< epochs in the running median
  int isb_min_samples = 10;          ///< epochs needed before the constraint is applied
};

/// What is known before an epoch is solved (all optional).
struct SppPrior {
  std::optional<Eigen::Vector3d> pos;  ///< a-priori position (linearisation start), ECEF m
  ClockPrior clocks;                   ///< inter-system clock offsets as a soft constraint
};

/// Per-satellite outcome of one SPP epoch.
struct SppSatellite {
  SatId sat;
  char band = 0, attr = 0;     ///< code used (RINEX 3), 0 if none
  double az = 0, el = 0;       ///< rad
  double residual_m = 0;       ///< post-fit code residual, m
  double variance_m2 = 0;      ///< a-priori pseudorange variance, m^2
  double weight = 0;           ///< robust weight factor 0..1 of the final fit
  double iono_m = 0, tropo_m = 0;  ///< model delays applied, m
  double cn0_dbhz = 0;
  double doppler_residual_mps = kNaN;  ///< post-fit range-rate residual, m/s
  bool used = false;
  bool excluded_by_raim = false;  ///< excluded by FDE or rejected by the robust step
  bool used_for_velocity = false;
  std::string note;            ///< why not used (mask, no ephemeris, ...), empty if used
};

struct SppSolution {
  GpsTime time;                ///< receiver epoch time (as in the observations)
  bool valid = false;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< ECEF, m
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< ECEF, m/s (zero if no velocity)
  bool has_velocity = false;
  Eigen::Matrix3d pos_cov = Eigen::Matrix3d::Zero();  ///< ECEF, m^2
  Eigen::Matrix3d vel_cov = Eigen::Matrix3d::Zero();  ///< ECEF, (m/s)^2
  std::array<double, kNumSystems> clock_m{};  ///< receiver clock per system, m
  bool clock_valid[kNumSystems] = {};
  double clock_drift_mps = 0.0;
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0, tdop = 0;
  int num_used = 0;
  int num_excluded = 0;
  int dof = 0;                 ///< redundancy of the final fit
  double chi2 = 0;             ///< weighted residual sum of squares of the final fit
  double chi2_threshold = 0;   ///< chi-square quantile (1 - raim_pfa) for dof
  bool consistent = false;     ///< chi-square test passed (dof >= 1)
  int clock_constraints = 0;   ///< inter-system clock prior rows used
  std::vector<SppSatellite> sats;
  std::string reason;  ///< why invalid, if so
};

/// Solves one epoch. `prior` is an a-priori position (e.g. last solution or header position);
/// the iteration also starts from the Earth centre when it is absent or fails.
SppSolution solveSpp(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                     const std::optional<Eigen::Vector3d>& prior = std::nullopt);
/// Same, with a clock prior as well.
SppSolution solveSpp(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                     const SppPrior& prior);

/// Solves the epochs of one receiver in time order: the last valid position is the prior of
/// the next epoch, and (opt.track_isb) the receiver's inter-system clock offsets, which are
/// constant over a session (receiver hardware delays plus system-time offsets), are tracked
/// as the running median of clock_s - clock_ref over the last isb_window epochs where both
/// systems had >= 3 satellites used; once isb_min_samples are collected they constrain the
/// next epochs with sigma isb_sigma_m, which removes one unknown per extra system and so
/// strengthens the geometry under blockage. ref is the first system seen (GPS when present).
/// GLONASS is never constrained (FDMA inter-frequency biases differ per satellite).
class SppSequence {
 public:
  explicit SppSequence(SppOptions opt) : opt_(std::move(opt)) {}
  SppSolution solve(const ObsEpoch& epoch, const NavData& nav);
  /// The clock prior the next epoch will use.
  ClockPrior clockPrior() const;
  /// Seeds the position prior (e.g. the RINEX header position) before the first epoch.
  void setPosition(const Eigen::Vector3d& p_e) { last_pos_ = p_e; }
  void reset();

 private:
  SppOptions opt_;
  std::optional<Eigen::Vector3d> last_pos_;
  int ref_ = -1;  ///< reference system index, -1 until the first valid solution
  std::array<std::vector<double>, kNumSystems> isb_;  ///< history (ring, newest last)
};

}  // namespace canyon::gnss
