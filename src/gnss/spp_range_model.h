#pragma once
// Pseudorange model of single-point positioning: which code to use per system, transmission
// time, satellite state, satellite clock and group delay, ionosphere choice, and the a-priori
// variance model. Internal to the SPP (spp.cpp); exposed for tests.
#include <optional>
#include <string>

#include "common/geodesy.h"
#include "common/time.h"
#include "gnss/ephemeris.h"
#include "gnss/observation.h"
#include "gnss/satellite_state.h"

namespace canyon::gnss {

/// Code for single-frequency SPP, in order of preference (first with a finite pseudorange):
///   GPS, QZS: 1C, then any band 1;  GAL: 1C, 1X, then any band 1;
///   BDS: band 2 (B1I: 2I, then any 2), then band 1 (B1C: 1P, 1X, 1D, then any 1);
///   GLO: 1C, then any band 1;  SBS: 1C;  IRN: band 5.
const SignalObs* selectSppSignal(const SatObs& so);

/// Carrier frequency of a signal, Hz (GLONASS channel k needed for G1/G2). 0 if unknown.
double signalFrequency(SatId sat, const SignalObs& sig, int glo_k);

/// Satellite group delay for a single-frequency user of `sig`, s, to be SUBTRACTED from the
/// satellite clock (IS-GPS-200 20.3.3.3.3.2, Galileo OS SIS ICD 5.1.5, BDS-SIS-ICD 5.2.4.10):
///   GPS/QZS L1: TGD, L2: (f1/f2)^2 TGD;  GAL E1: BGD (E5a/E1 for F/NAV clocks, E5b/E1 for
///   I/NAV), E5a: (f1/f5a)^2 BGD_E5a, E5b: (f1/f5b)^2 BGD_E5b;  BDS B1I: TGD1, B2I: TGD2,
///   B3I: 0 (clock reference); other signals 0.
/// `galileo_fnav`: the clock came from an F/NAV record.
double groupDelay(SatId sat, const SignalObs& sig, const std::array<double, 2>& tgd,
                  bool galileo_fnav);

/// Satellite part of one pseudorange, independent of the receiver position.
struct SppSatellitePrep {
  SatId sat;
  const SignalObs* sig = nullptr;
  double freq_hz = 0.0;
  GpsTime t_tx;                 ///< transmission time, GPST
  SatState state;               ///< at t_tx
  double pr_m = 0.0;            ///< measured pseudorange
  double pr_sat_corr_m = 0.0;   ///< pr + c (dt_s - group delay)
  double cn0_dbhz = kNaN;
};

/// Chooses the code, iterates the transmission time t_tx = t_rx - P/c - dt_s(t_tx) and
/// evaluates the satellite state. nullopt (with `why`) when the satellite cannot be used.
std::optional<SppSatellitePrep> prepareSatellite(const SatObs& so, GpsTime t_rx, const NavData& nav,
                                                 std::string* why = nullptr);

/// Ionospheric group delay on frequency f, m, and its variance. BeiDou satellites use the BDS
/// Klobuchar model with BDS coefficients when present; every other case uses the GPS Klobuchar
/// coefficients (falling back to the BDS ones). Variance (0.5 I)^2; without any model the delay
/// is 0 with a variance of (5 m scaled to f)^2.
double ionoDelay(const NavData& nav, SatId sat, double freq_hz, GpsTime t, const Geodetic& rx,
                 const AzEl& azel, double& variance_m2);

/// Variance of the troposphere model residual, m^2: (0.3 / (sin(el) + 0.1))^2.
double tropoVariance(double el);

}  // namespace canyon::gnss
