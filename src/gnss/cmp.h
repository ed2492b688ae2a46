#pragma once
// Code minus phase, per satellite and signal, and its epoch difference.
//
//   CMP = P - lambda Phi = 2 I + MP_P - lambda N + (code noise)          [m]
// (I: ionospheric code delay on that carrier, MP_P: code multipath; phase multipath and noise
// are negligible beside the code's). On one continuous phase arc the ambiguity cancels in the
// epoch difference
//   dCMP(t) = CMP(t) - CMP(t_prev) = 2 dI + dMP_P + noise,
// which the CMP stochastic model uses; removing dI is the caller's job (stochastic_model.h).
#include <map>
#include <vector>

#include "gnss/observation.h"

namespace canyon::gnss {

/// Carrier wavelength (m) of a signal band of a satellite; GLONASS FDMA bands look the channel
/// up in glonass_channels (slot -> k, from the RINEX header). NaN if unknown.
double signalWavelength(SatId sat, char band, const std::map<int, int>& glonass_channels = {});

/// P - lambda Phi in metres; NaN if either is missing (NaN or 0) or lambda is not finite.
double codeMinusPhase(double code_m, double phase_cyc, double wavelength_m);

/// One signal of one satellite.
struct SignalKey {
  SatId sat;
  char band = '1';
  char attr = 'C';
  auto operator<=>(const SignalKey&) const = default;
};

struct CmpObs {
  SatId sat;
  char band = '1';
  char attr = 'C';
  double cmp_m = kNaN;   ///< P - lambda Phi, m
  double dcmp_m = kNaN;  ///< CMP(t) - CMP(t_prev) on the same arc, m; NaN if not available
};

/// CMP of every signal of the epoch with both code and phase.
std::vector<CmpObs> codeMinusPhase(const ObsEpoch& epoch,
                                   const std::map<int, int>& glonass_channels = {});

/// Fills cur[i].dcmp_m from the same signal in prev, except for signals listed in `new_arc`
/// (slipped or new this epoch, e.g. SlipReport::newArcs()): there the ambiguity changed.
void differenceCmp(const std::vector<CmpObs>& prev, std::vector<CmpObs>& cur,
                   const std::vector<SignalKey>& new_arc = {});

}  // namespace canyon::gnss
