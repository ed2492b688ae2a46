#pragma once
// The signals the simulated receivers track, per constellation (RINEX 3 band + attribute),
// with their C/N0 against the L1-class signal of the same satellite:
//   GPS      L1 C/A (1C), L2 semi-codeless P(Y) (2W, -5 dB), L5 Q (5Q, +1 dB)
//   GLONASS  G1 C/A (1C), G2 C/A (2C, -2 dB)
//   Galileo  E1 C (1C), E5a Q (5Q, +1 dB)
//   BeiDou   B1I (2I), B3I (6I, +1 dB)
//   QZSS     L1 C/A (1C), L2C L (2L, -2 dB), L5 Q (5Q, +1 dB)
// The first signal of each system is the reference: sky.csv reports its multipath.
#include <vector>

#include "gnss/satellite_id.h"

namespace canyon::sim {

struct SimSignal {
  char band = '1', attr = 'C';
  double cn0_offset_db = 0.0;  ///< dB against the system's first signal
};

inline const std::vector<SimSignal>& simSignals(gnss::System s) {
  using gnss::System;
  static const std::vector<SimSignal> gps{{'1', 'C', 0.0}, {'2', 'W', -5.0}, {'5', 'Q', 1.0}};
  static const std::vector<SimSignal> glo{{'1', 'C', 0.0}, {'2', 'C', -2.0}};
  static const std::vector<SimSignal> gal{{'1', 'C', 0.0}, {'5', 'Q', 1.0}};
  static const std::vector<SimSignal> bds{{'2', 'I', 0.0}, {'6', 'I', 1.0}};
  static const std::vector<SimSignal> qzs{{'1', 'C', 0.0}, {'2', 'L', -2.0}, {'5', 'Q', 1.0}};
  static const std::vector<SimSignal> none;
  switch (s) {
    case System::GPS: return gps;
    case System::GLO: return glo;
    case System::GAL: return gal;
    case System::BDS: return bds;
    case System::QZS: return qzs;
    default: return none;
  }
}

}  // namespace canyon::sim
