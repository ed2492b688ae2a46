#pragma once
// The end-of-run summary: one line on stderr, and optionally a JSON file (--summary).
#include <string>

#include "config/registry.h"
#include "pipeline/solve_config.h"
#include "pipeline/run_stats.h"

namespace canyon::app {

std::string summaryLine(const std::string& command, const std::string& mode, const pipeline::RunStats& st);
void writeSummaryJson(const std::string& path, const pipeline::SolveConfig& cfg, const config::Registry& reg,
                      const pipeline::RunStats& st);
/// The estimator's events (window restarts and their causes, epochs whose GNSS was dropped) as CSV.
void writeEventsCsv(const std::string& path, const pipeline::RunStats& st);

}  // namespace canyon::app
