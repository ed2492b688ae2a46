#include "eval/report.h"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "common/json_writer.h"

namespace canyon {
namespace {

std::string pct(double f) { return std::isfinite(f) ? fmt::format("{:10.2f}", 100.0 * f) : fmt::format("{:>10}", "-"); }
std::string metres(double v) { return std::isfinite(v) ? fmt::format("{:10.4f}", v) : fmt::format("{:>10}", "-"); }

// One row per figure: label, and the getter applied to each group.
struct Figure {
  const char* label;
  const char* key;
  double ErrorStats::*field;
};
constexpr Figure kFigures[] = {
    {"RMS E (m)", "rms_e_m", &ErrorStats::rms_e},
    {"RMS N (m)", "rms_n_m", &ErrorStats::rms_n},
    {"RMS U (m)", "rms_u_m", &ErrorStats::rms_u},
    {"RMS horizontal (m)", "rms_h_m", &ErrorStats::rms_h},
    {"RMS 3D (m)", "rms_3d_m", &ErrorStats::rms_3d},
    {"mean E (m)", "mean_e_m", &ErrorStats::mean_e},
    {"mean N (m)", "mean_n_m", &ErrorStats::mean_n},
    {"mean U (m)", "mean_u_m", &ErrorStats::mean_u},
    {"50% horizontal (m)", "p50_h_m", &ErrorStats::p50_h},
    {"68% horizontal (m)", "p68_h_m", &ErrorStats::p68_h},
    {"95% horizontal (m)", "p95_h_m", &ErrorStats::p95_h},
    {"50% 3D (m)", "p50_3d_m", &ErrorStats::p50_3d},
    {"68% 3D (m)", "p68_3d_m", &ErrorStats::p68_3d},
    {"95% 3D (m)", "p95_3d_m", &ErrorStats::p95_3d},
    {"max 3D (m)", "max_3d_m", &ErrorStats::max_3d},
};

void groupJson(JsonWriter& j, const char* key, const GroupMetrics& g) {
  j.beginObject(key)
      .value("epochs", g.epochs)
      .value("availability", g.availability)
      .value("fix_rate", g.fix_rate)
      .value("wrong_fix_rate", g.wrong_fix_rate)
      .value("covariance_epochs", g.covariance_epochs)
      .value("inside_3sigma", g.inside_3sigma)
      .value("median_nees", g.median_nees);
  for (const auto& f : kFigures) j.value(f.key, g.error.*f.field);
  j.endObject();
}

}  // namespace

void printReport(std::ostream& out, const EvalMetrics& m, const ReportInfo& info) {
  const MatchResult& c = m.match;
  if (!info.solution.empty()) out << "solution: " << info.solution << '\n';
  if (!info.truth.empty()) out << "truth:    " << info.truth << '\n';
  out << fmt::format(
      "epochs:   {} in solution, {} matched, {} without truth, {} without position; {} expected "
      "(nominal interval {:.3f} s)\n\n",
      c.solution_epochs, m.all.epochs, c.unmatched, c.no_solution, c.expected_epochs, c.nominal_interval_s);
  out << fmt::format("{:<20}{:>10}{:>10}\n", "", "all", "fixed");
  out << fmt::format("{:<20}{:>10}{:>10}\n", "epochs", m.all.epochs, m.fixed.epochs);
  out << fmt::format("{:<20}{}{}\n", "availability (%)", pct(m.all.availability), pct(m.fixed.availability));
  out << fmt::format("{:<20}{}{}\n", "fix rate (%)", pct(m.all.fix_rate), pct(m.fixed.fix_rate));
  out << fmt::format("{:<20}{}{}\n", "wrong-fix rate (%)", pct(m.all.wrong_fix_rate),
                     pct(m.fixed.wrong_fix_rate));
  for (const auto& f : kFigures)
    out << fmt::format("{:<20}{}{}\n", f.label, metres(m.all.error.*f.field), metres(m.fixed.error.*f.field));
  const auto nees = [](double v) { return std::isfinite(v) ? fmt::format("{:10.2f}", v) : fmt::format("{:>10}", "-"); };
  out << fmt::format("{:<20}{}{}\n", "inside 3 sigma (%)", pct(m.all.inside_3sigma), pct(m.fixed.inside_3sigma));
  out << fmt::format("{:<20}{}{}\n", "median NEES", nees(m.all.median_nees), nees(m.fixed.median_nees));
  out << fmt::format("(wrong fix: fixed epoch with 3D error > {:.2f} m)\n", m.wrong_fix_threshold_m);
  out << fmt::format("(the solution's covariance, over {} epochs that have one: honest gives 99.73 % inside its "
                     "3-sigma ellipsoid and a median NEES of {:.2f})\n",
                     m.all.covariance_epochs, kNeesMedian);
}

std::string reportJson(const EvalMetrics& m, const ReportInfo& info) {
  const MatchResult& c = m.match;
  JsonWriter j;
  j.beginObject()
      .value("solution", info.solution)
      .value("truth", info.truth)
      .value("solution_epochs", c.solution_epochs)
      .value("matched", m.all.epochs)
      .value("unmatched", c.unmatched)
      .value("no_solution", c.no_solution)
      .value("truth_epochs_in_span", c.truth_epochs_in_span)
      .value("expected_epochs", c.expected_epochs)
      .value("nominal_interval_s", c.nominal_interval_s)
      .value("wrong_fix_threshold_m", m.wrong_fix_threshold_m)
      .value("fixed_epochs", m.fixed_epochs)
      .value("wrong_fixes", m.wrong_fixes);
  groupJson(j, "all", m.all);
  groupJson(j, "fixed", m.fixed);
  j.endObject();
  return j.str();
}

void writeErrorCsv(std::ostream& out, const MatchResult& m) {
  out << "gps_week,gps_tow_s,gps_time_ns,e_m,n_m,u_m,h_m,err_3d_m,quality,interpolated\n";
  for (const auto& e : m.errors)
    out << fmt::format("{},{:.6f},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{}\n", e.time.week(), e.time.tow(),
                       e.time.ns, e.enu.x(), e.enu.y(), e.enu.z(), std::hypot(e.enu.x(), e.enu.y()), e.enu.norm(),
                       static_cast<int>(e.quality), e.interpolated ? 1 : 0);
}

}  // namespace canyon
