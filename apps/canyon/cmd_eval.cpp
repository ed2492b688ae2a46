// canyon eval: errors of a solution against truth; see docs/cli.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "apps/canyon/plots.h"
#include "eval/matching.h"
#include "eval/metrics.h"
#include "eval/report.h"
#include "solution/readers.h"

namespace canyon::app {
namespace {

Eigen::Vector3d parseVector3(const std::string& text, const char* what) {
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%lf %c %lf %c %lf %c", &v.x(), &c1, &v.y(), &c2, &v.z(), &rest) != 5 || c1 != ',' ||
      c2 != ',' || !v.allFinite())
    throw UsageError(std::string(what) + ": expected X,Y,Z in metres, got '" + text + "'");
  return v;
}

struct EvalArgs {
  std::string truth, truth_point, solution, json, plots, errors_csv, lever_arm;
  double wrong_fix_m = 0.10;
  bool strict = false;
};

int runEval(const EvalArgs& a) {
  if (a.truth.empty() == a.truth_point.empty()) throw UsageError("give exactly one of --truth FILE or --truth-point LAT,LON,H");
  if (!a.lever_arm.empty() && a.truth.empty()) throw UsageError("--lever-arm needs --truth with attitude (a dataset truth.csv)");
  Diagnostics diag(a.strict);
  diag.setSink([](const Warning& w) { std::fprintf(stderr, "canyon: warning: %s\n", w.toString().c_str()); });
  const std::vector<SolutionEpoch> sol = readTrajectory(a.solution, diag);
  std::vector<SolutionEpoch> truth;
  MatchResult match;
  ReportInfo info{a.solution, a.truth};
  if (!a.truth.empty()) {
    truth = readTrajectory(a.truth, diag);
    if (!a.lever_arm.empty()) {
      try {
        moveTruthToLeverArm(truth, parseVector3(a.lever_arm, "--lever-arm"));
      } catch (const std::invalid_argument& e) {
        throw InputError(a.truth, 0, e.what());
      }
    }
    match = matchToTruth(sol, truth);
  } else {
    const Eigen::Vector3d p = parseTruthPoint(a.truth_point);
    match = matchToPoint(sol, p);
    info.truth = "point " + a.truth_point;
    SolutionEpoch t;
    t.pos = p;
    truth = {t};
  }
  if (match.errors.empty())
    throw InputError(a.solution, 0, "no solution epoch overlaps the truth in time (check time systems and files)");
  const EvalMetrics m = computeMetrics(match, a.wrong_fix_m);
  printReport(std::cout, m, info);
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    if (!f) throw std::runtime_error("cannot write " + a.json);
    f << reportJson(m, info);
  }
  if (!a.errors_csv.empty()) {
    std::ofstream f(a.errors_csv);
    if (!f) throw std::runtime_error("cannot write " + a.errors_csv);
    writeErrorCsv(f, match);
  }
  if (!a.plots.empty()) writePlots(a.plots, sol, truth, match);
  return kExitOk;
}

}  // namespace

Command addEvalCommand(CLI::App& root) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* c = root.add_subcommand("eval", "Evaluate a solution against a truth trajectory or point");
  c->add_option("--truth", args->truth, "truth: dataset truth.csv, .pos, or week,tow,lat,lon,h CSV");
  c->add_option("--truth-point", args->truth_point, "fixed truth point LAT,LON,H (deg, deg, m)");
  c->add_option("--solution", args->solution, "solution file (.pos or canyon .csv)")->required();
  c->add_option("--json", args->json, "write the figures as JSON");
  c->add_option("--plots", args->plots, "write PNG plots to this folder (python3-matplotlib)");
  c->add_option("--errors-csv", args->errors_csv, "write per-epoch ENU errors as CSV");
  c->add_option("--wrong-fix-threshold", args->wrong_fix_m, "3D error of a wrong fix, m (default 0.10)");
  c->add_option("--lever-arm", args->lever_arm,
                 "X,Y,Z body-frame offset (m) of the solution's point, e.g. the antenna for spp/rtk "
                 "solutions against a dataset truth.csv (its calib.yaml gnss lever_arm_b)");
  c->add_flag("--strict", args->strict, "treat warnings about damaged input as errors (exit 3)");
  return {c, [args] { return runEval(*args); }};
}

}  // namespace canyon::app
