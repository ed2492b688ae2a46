#pragma once
// Observations of one simulated receiver (rover on the vehicle or the reference station).
//
// Per epoch (receiver time tag t_k = start + k / rate, the receiver clock offset dtr making the
// true reception time t = t_k - dtr) and per satellite with an ephemeris (canyon's own
// satelliteState on the given navigation data, so an estimator using the same nav file sees
// consistent orbits and clocks):
//   light time   t_tx = t - rho / c, rho = geometricRange (Sagnac included), iterated
//   state        rover: LOS if the ray to the satellite is clear (CityModel::blocked), else NLOS
//                if a facade reflection exists (the one with the least extra path, up to
//                nlos.max_excess_m; needs nlos.enabled), else blocked. The base is in the open.
//   C/N0         losCn0 - attenuation (NLOS) - diffraction (blocked); tracked if above
//                cn0_min and the elevation mask
//   code   P = rho + c (dtr - dts + gd) + I (f1/f)^2 + T + mp_code + excess + n_code
//   phase  L = (rho + c (dtr - dts) - I (f1/f)^2 + T + mp_phase + excess + n_phase) / lambda + N
//   Doppler D = -(drho/dt + c (ddtr - ddts) + dexcess/dt) / lambda + n_dop / lambda
// with gd the satellite group delay a single-frequency user removes (gnss::groupDelay), N an
// integer per continuous arc; a new arc (acquisition after the first epoch) or a slip (random,
// rate_per_min, or with nlos_probability at a LOS/NLOS change) changes N and sets LLI bit 0.
// Multipath: per signal, Gauss-Markov code and phase errors of multipathSigma(el).
// Each satellite draws from its own random stream (run seed, receiver name, satellite), so the
// data of one satellite do not depend on which others are visible.
#include <cstdint>
#include <string>
#include <vector>

#include "gnss/ephemeris.h"
#include "gnss/observation.h"
#include "sim/dataset_writer.h"
#include "sim/world.h"

namespace canyon::sim {

enum class SkyState : uint8_t { LOS, NLOS, Blocked };
const char* skyStateName(SkyState s);

/// One satellite above the horizon at one epoch (rover only).
struct SkyRow {
  int64_t t_ns = 0;              ///< receiver time tag
  gnss::SatId sat;
  double el = 0.0, az = 0.0;     ///< rad
  SkyState state = SkyState::LOS;
  bool tracked = false;          ///< some signal tracked (above mask and C/N0 threshold)
  double cn0_dbhz = 0.0;         ///< first signal, after losses
  double multipath_m = 0.0;      ///< first signal's code multipath (0 with multipath off)
  double excess_m = 0.0;         ///< NLOS extra path, m (0 unless NLOS)
};

struct ReceiverSetup {
  std::string name;           ///< "rover" | "base": random streams and marker name
  bool rover = true;          ///< moves with the vehicle and sees the city; else fixed at base_station_ecef
  double rate_hz = 10.0;
  double clock_bias_s = 0.0, clock_drift_sps = 0.0;  ///< at the start (if clocks enabled)
};

struct ReceiverOutput {
  gnss::ObsData obs;
  std::vector<SkyRow> sky;           ///< rover only
  std::vector<double> clock_bias_s;  ///< true dtr per epoch
};

ReceiverOutput simulateReceiver(const World& world, const gnss::NavData& nav, const ReceiverSetup& setup,
                                const ProgressFn& progress = {});

}  // namespace canyon::sim
