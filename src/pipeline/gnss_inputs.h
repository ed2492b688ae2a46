#pragma once
// Loading the GNSS inputs of a run in one place: rover (and base) observations and every
// navigation file merged. Reader warnings go to `diag`; unusable files throw InputError.
#include <optional>

#include "common/diagnostics.h"
#include "pipeline/solve_config.h"
#include "gnss/ephemeris.h"
#include "gnss/observation.h"

namespace canyon::pipeline {

struct GnssInputs {
  gnss::ObsData rover;
  std::optional<gnss::ObsData> base;
  gnss::NavData nav;
};

/// Throws UsageError when a required input is missing for the mode.
GnssInputs loadGnssInputs(const SolveConfig& cfg, Diagnostics& diag);

}  // namespace canyon::pipeline
