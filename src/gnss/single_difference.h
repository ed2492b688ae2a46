#pragma once
// Rover-base pairing and single differences (rover minus base) per satellite and signal — the
// measurement layer of RTK. Double differences are formed by the estimator's factors.
//
// Pairing is causal: a rover epoch uses the base epoch at the same time (within a tolerance),
// else the latest earlier base epoch no older than max_age_s (a base at a lower rate, or with
// millisecond time-tag offsets, still pairs). The satellite geometry is computed per receiver at
// its own transmission time, so the satellite clock cancels in the single difference, and the
// base's range is evaluated at its known position. Troposphere: the Saastamoinen/Niell model
// difference (rover minus base) is removed from the observations; ionosphere is left (short
// baselines) — the caller may model it.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gnss/ephemeris.h"
#include "gnss/observation.h"

namespace canyon::gnss {

class BaseAligner {
 public:
  BaseAligner(const std::vector<ObsEpoch>& base, double tolerance_s, double max_age_s);
  /// Base epoch for a rover epoch, or nullptr; `age_s` = rover time - base time.
  const ObsEpoch* pair(GpsTime rover_t, double& age_s);

 private:
  const std::vector<ObsEpoch>& base_;
  double tol_, max_age_;
  std::size_t next_ = 0;
};

struct SdOptions {
  double elevation_mask_deg = 10.0;
  unsigned systems_mask = 0x7F;
  double cn0_mask_dbhz = 0.0;
  bool use_tropo = true;
};

/// One signal of one satellite, rover minus base.
struct SignalSd {
  SatId sat;
  char band = '1', attr = 'C';
  double freq_hz = 0.0, wavelength_m = 0.0;
  double code_m = kNaN;        ///< SD pseudorange minus SD troposphere model, m
  double phase_m = kNaN;       ///< SD carrier phase (lambda Phi) minus SD troposphere model, m
  double rover_code_m = kNaN, rover_phase_cyc = kNaN, base_code_m = kNaN, base_phase_cyc = kNaN;
  double rover_doppler_hz = kNaN;
  double cn0_dbhz = kNaN;      ///< rover
  bool rover_lli = false, base_lli = false;
  double el = 0.0, az = 0.0;   ///< at the rover a-priori position, rad
  Eigen::Vector3d sat_pos_rover = Eigen::Vector3d::Zero();  ///< ECEF at rover transmission
  Eigen::Vector3d sat_vel = Eigen::Vector3d::Zero();
  double sat_clock_drift_mps = 0.0;  ///< c * d(dt_s)/dt
  double base_range_m = 0.0;         ///< Sagnac range base -> satellite (base transmission time)
  double sat_variance_m2 = 0.0;      ///< broadcast orbit/clock variance
};

struct SdEpoch {
  GpsTime time;
  double age_s = 0.0;
  std::vector<SignalSd> signals;  ///< grouped by satellite, then band
};

/// Builds the single differences of one rover/base epoch pair. `rover_apriori`: ECEF position used
/// for elevations and the troposphere model (e.g. from SPP).
SdEpoch singleDifferences(const ObsEpoch& rover, const ObsEpoch& base, double age_s, const NavData& nav,
                          const Eigen::Vector3d& base_pos, const Eigen::Vector3d& rover_apriori, const SdOptions& opt);

/// Tracking attribute chosen for a band when several are present in both receivers, most
/// preferred first (e.g. GPS L2: W, then L, X, S, C).
const char* attributePreference(System sys, char band);

}  // namespace canyon::gnss
