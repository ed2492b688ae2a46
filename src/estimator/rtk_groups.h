#pragma once
// The DD phase groups of the current epoch as the RTK estimator added them to the window
// (shared by the estimator and its ambiguity fixing, rtk_fixing.cpp).
#include <vector>

#include <ceres/ceres.h>

#include "estimator/dd_factors.h"
#include "estimator/gnss_window.h"
#include "gnss/single_difference.h"

namespace canyon::estimator {

/// One group (system, band): the reference satellite first.
struct PhaseGroupRef {
  std::vector<const gnss::SignalSd*> sigs;
  std::vector<AmbiguityKey> keys;
  std::vector<Ambiguity*> ambs;
  std::vector<double> sigma_m;  ///< SD sigma per satellite, m
  DdPhaseFactor* factor = nullptr;
  ceres::ResidualBlockId id = nullptr;
  bool fixable = true;
};

}  // namespace canyon::estimator
