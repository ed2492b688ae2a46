#pragma once
// Synthetic satellites for the SPP core tests: satellites placed at given azimuth/elevation a
// fixed distance from a receiver, with exact pseudoranges and range rates.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "common/geodesy.h"
#include "gnss/atmosphere.h"
#include "gnss/spp_velocity.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss::testing {

struct SynthSat {
  SatId sat;
  double az_deg = 0, el_deg = 0;
};

inline Eigen::Vector3d receiverEcef() {
  return geodeticToEcef(Geodetic{35.13 * kDeg, 136.98 * kDeg, 105.0});
}

inline Eigen::Vector3d satelliteAt(const Eigen::Vector3d& rx, double az_deg, double el_deg,
                                   double dist_m = 20000e3) {
  const double az = az_deg * kDeg, el = el_deg * kDeg;
  const Eigen::Vector3d enu(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
  return enuToEcef(enu * dist_m, rx);
}

/// Eight GPS satellites spread over the sky.
inline std::vector<SynthSat> eightGps() {
  return {{{System::GPS, 1}, 0, 85},   {{System::GPS, 2}, 30, 40},  {{System::GPS, 3}, 95, 25},
          {{System::GPS, 4}, 150, 55}, {{System::GPS, 5}, 200, 15}, {{System::GPS, 6}, 250, 35},
          {{System::GPS, 7}, 310, 20}, {{System::GPS, 8}, 340, 60}};
}

/// Exact pseudoranges with a clock per system (clock_m indexed by system) plus N(0, sigma^2).
inline std::vector<RangeMeasurement> makeRanges(const std::vector<SynthSat>& sats,
                                                const Eigen::Vector3d& rx,
                                                const std::array<double, kNumSystems>& clock_m,
                                                double sigma = 0.0, std::mt19937* rng = nullptr,
                                                double variance = 1.0) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<RangeMeasurement> out;
  for (const auto& s : sats) {
    RangeMeasurement m;
    m.sat = s.sat;
    m.sat_pos = satelliteAt(rx, s.az_deg, s.el_deg);
    m.pr_m = geometricRange(m.sat_pos, rx) + clock_m[static_cast<size_t>(systemIndex(s.sat.sys))];
    if (rng && sigma > 0) m.pr_m += sigma * n01(*rng);
    m.variance_m2 = variance;
    out.push_back(m);
  }
  return out;
}

}  // namespace canyon::gnss::testing
