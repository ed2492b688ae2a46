#pragma once
// Raw GNSS observations of one receiver, as read from RINEX and used by every estimator.
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/time.h"
#include "gnss/satellite_id.h"

namespace canyon::gnss {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One signal of one satellite at one epoch. RINEX 3 naming: band digit + tracking attribute,
/// e.g. band '1', attr 'C' is GPS L1 C/A. Missing values are NaN.
struct SignalObs {
  char band = '1';
  char attr = 'C';
  double code_m = kNaN;      ///< pseudorange, m
  double phase_cyc = kNaN;   ///< carrier phase, cycles
  double doppler_hz = kNaN;  ///< Doppler, Hz (positive when approaching)
  double cn0_dbhz = kNaN;    ///< carrier-to-noise density, dB-Hz
  uint8_t lli = 0;           ///< loss-of-lock indicator of the phase (bit 0: slip possible)
  uint8_t ssi = 0;           ///< signal strength indicator 1..9 (0 unknown), of the phase

  std::string code() const { return {band, attr}; }  ///< "1C"
};

struct SatObs {
  SatId sat;
  std::vector<SignalObs> signals;
  const SignalObs* find(char band, char attr = 0) const;  ///< attr 0: first of that band
};

/// One epoch record. flag: RINEX epoch flag (0 OK, 1 power failure since last epoch, 2-5 events).
struct ObsEpoch {
  GpsTime time;
  int flag = 0;
  double rx_clock_offset_s = 0.0;  ///< receiver clock offset if reported, s
  std::vector<SatObs> sats;
  const SatObs* find(SatId s) const;
};

/// Observation-file header fields that processing needs.
struct ObsHeader {
  double version = 3.04;
  char file_system = 'M';  ///< 'G','R','E','C','J','M' (mixed)
  std::string marker_name, receiver_type, antenna_type, program;
  Eigen::Vector3d approx_pos = Eigen::Vector3d::Zero();  ///< ECEF, m (zero if absent)
  Eigen::Vector3d antenna_delta_hen = Eigen::Vector3d::Zero();  ///< height, east, north, m
  /// Observation types per system letter, as RINEX 3 three-character codes ("C1C", "L2W").
  /// RINEX 2 files are mapped to RINEX 3 codes on reading (C1->C1C, P2->C2W, L2->L2W, ...).
  std::map<char, std::vector<std::string>> obs_types;
  /// SYS / PHASE SHIFT: (system, code) -> correction in cycles.
  std::map<std::pair<char, std::string>, double> phase_shifts;
  std::map<int, int> glonass_slots;  ///< slot (PRN) -> frequency channel k
  double interval_s = 0.0;
  GpsTime first_obs;
  bool has_first_obs = false;
  int leap_seconds = 0;  ///< LEAP SECONDS if present
};

struct ObsData {
  ObsHeader header;
  std::vector<ObsEpoch> epochs;  ///< in file order; event-only records (flag 2-5) are not stored
};

}  // namespace canyon::gnss
