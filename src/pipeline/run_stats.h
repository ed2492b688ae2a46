#pragma once
// What a run did, for the one-line summary on stderr and the --summary JSON.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "common/time.h"
#include "estimator/rejection.h"

namespace canyon::pipeline {

/// A decision of the estimator at one epoch: a window restart, an epoch's GNSS dropped, a
/// satellite taken out by a gate (detail: the satellite) or a signal by the outlier test
/// (detail: the satellite and its band).
struct EstimatorEvent {
  GpsTime time;
  std::string what;    ///< the kind, counted by --summary
  std::string detail;  ///< empty, or what it applies to
};

struct RunStats {
  std::size_t epochs = 0;          ///< rover epochs processed
  std::size_t solutions = 0;       ///< epochs with a solution written
  std::array<std::size_t, 8> by_quality{};  ///< index = Quality value
  std::size_t rejected_obs = 0;    ///< observations excluded (masks, RAIM, outliers)
  std::size_t warnings = 0;        ///< input warnings
  std::size_t gated_fixes = 0;     ///< spp: fixes the Doppler filter rejected (position coasted)
  std::size_t window_restarts = 0; ///< rtk modes: sliding-window restarts (gaps, divergence, SPP disagreement)
  double seconds = 0.0;            ///< wall time of the whole run
  std::vector<EstimatorEvent> events;  ///< rtk modes, in time order (`canyon solve --events`)

  /// Records the epoch's restart or note, if it has one.
  void noteEvent(GpsTime t, bool restarted, const std::string& note) {
    window_restarts += restarted ? 1 : 0;
    if (restarted || !note.empty()) events.push_back({t, note.empty() ? "window reset" : note, {}});
  }

  /// Records each satellite or signal the window left out of the epoch at t.
  void noteRejections(GpsTime t, const std::vector<estimator::Rejection>& rejections) {
    for (const estimator::Rejection& r : rejections)
      events.push_back({t, r.name(), r.sat.toString() + (r.band ? std::string(" band ") + r.band : std::string())});
  }

  double fixRate() const {
    return solutions ? static_cast<double>(by_quality[1]) / static_cast<double>(solutions) : 0.0;
  }
};

}  // namespace canyon::pipeline
