#pragma once
// A satellite's observations that the RTK window left out of one epoch, and why: the reasons
// behind the "rejected observations" count, one by one (canyon solve --events).
#include "gnss/satellite_id.h"

namespace canyon::estimator {

struct Rejection {
  enum class Kind {
    CodeGate,     ///< rtk-ins: code far from the IMU prediction; code and phase sit out
    DopplerGate,  ///< rtk-ins: range rate far from the IMU-predicted velocity; all of it sits out
    CodeOutlier,  ///< a DD code residual beyond rtk.outlier_sigma after the solve
    PhaseOutlier  ///< a DD phase residual beyond it; the arc restarts as after a slip
  };
  Kind kind;
  gnss::SatId sat;
  char band = 0;  ///< outliers: the RINEX band ('1', '2', '5', ...); a gate takes every band

  /// The event's kind, as --events and --summary write it.
  const char* name() const {
    switch (kind) {
      case Kind::CodeGate: return "code gate";
      case Kind::DopplerGate: return "Doppler gate";
      case Kind::CodeOutlier: return "code outlier";
      case Kind::PhaseOutlier: return "phase outlier";
    }
    return "rejection";
  }
};

}  // namespace canyon::estimator
