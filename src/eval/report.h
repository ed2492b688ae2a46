#pragma once
// Presenting an evaluation: the text table of `canyon eval`, the same figures as JSON (--json),
// and the per-epoch errors as CSV for plotting.
#include <iosfwd>
#include <string>

#include "eval/matching.h"
#include "eval/metrics.h"

namespace canyon {

/// What was compared, for the report's header.
struct ReportInfo {
  std::string solution;  ///< solution file name
  std::string truth;     ///< truth file name, or "point LAT,LON,H"
};

/// Counts, then one row per figure with columns "all" and "fixed". Rates in %, errors in m with
/// 4 decimals; "-" where a group is empty.
void printReport(std::ostream& out, const EvalMetrics& m, const ReportInfo& info = {});

/// The same figures as a JSON object. Rates as fractions 0..1, errors in metres (keys end in
/// _m), NaN as null. Top level: solution, truth, the MatchResult counts, wrong_fix_threshold_m,
/// fixed_epochs, wrong_fixes, and objects "all" and "fixed" with epochs, availability, fix_rate,
/// wrong_fix_rate, rms_{e,n,u,h,3d}_m, mean_{e,n,u}_m, p{50,68,95}_{h,3d}_m, max_3d_m.
std::string reportJson(const EvalMetrics& m, const ReportInfo& info = {});

/// Header "gps_week,gps_tow_s,gps_time_ns,e_m,n_m,u_m,h_m,err_3d_m,quality,interpolated", one row
/// per matched epoch in solution order.
void writeErrorCsv(std::ostream& out, const MatchResult& m);

}  // namespace canyon
