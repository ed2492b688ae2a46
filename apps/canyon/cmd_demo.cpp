// canyon demo: the built-in default job (docs/cli.md). Simulates the built-in urban-canyon
// scenario, solves it with every mode this build has, scores each against the truth and prints
// the comparison table; DIR gets the dataset, the solutions, report.md, report.json and plots.
// The real-data comparison with rnx2rtkp is bench/compare_rtklib.sh.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "apps/canyon/plots.h"
#include "common/json_writer.h"
#include "common/progress.h"
#include "config/calibration_yaml.h"
#include "eval/matching.h"
#include "eval/metrics.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_rtk.h"
#include "pipeline/run_rtk_ins.h"
#include "pipeline/run_spp.h"
#include "sim/scenario_yaml.h"
#include "sim/simulate.h"
#include "solution/readers.h"
#include "solution/writers.h"

namespace canyon::app {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "out/demo";
  std::string scenario = "urban-canyon";
  double duration_s = 120.0;
  uint64_t seed = 1;
};

// One row of the comparison: a mode and the settings that differ from the defaults.
struct Run {
  std::string label, mode, stochastic;
};

// The runs of this build. The paper's schemes A-D need rtk-ins-vision (the fusion of the
// stereo front-end), which is not in this build; they are listed as such.
const std::vector<Run> kRuns = {
    {"spp", "spp", "elevation"},
    {"rtk, elevation model", "rtk", "elevation"},
    {"rtk, CMP model", "rtk", "cmp"},
    {"rtk-ins, elevation model", "rtk-ins", "elevation"},
    {"rtk-ins, CMP model", "rtk-ins", "cmp"},
};
const char* kPending[] = {"A: rtk-ins-vision, elevation, no removal", "B: rtk-ins-vision, elevation, removal",
                          "C: rtk-ins-vision, CMP, no removal", "D: rtk-ins-vision, CMP, removal"};

struct Row {
  Run run;
  EvalMetrics m;
  double seconds = 0.0;
  std::size_t solutions = 0;
};

Row solveAndScore(const Run& r, const std::string& dataset, const std::string& out_dir,
                  const std::vector<SolutionEpoch>& truth_body, const Eigen::Vector3d& lever_b) {
  pipeline::SolveConfig cfg;
  config::Registry reg;
  cfg.bind(reg);
  for (const auto& kv : pipeline::presetAssignments("vehicle")) reg.setAssignment(kv);
  cfg.mode = r.mode;
  cfg.stochastic = r.stochastic;
  cfg.input.dataset = dataset;
  cfg.applyDataset();
  cfg.validate();
  const auto t0 = std::chrono::steady_clock::now();
  Diagnostics diag;
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(cfg, diag);
  const std::string stem = fmt::format("{}_{}", r.mode, r.stochastic);
  const std::string file = fmt::format("{}/{}.pos", out_dir, stem);
  SolutionInfo info;
  info.mode = r.mode;
  info.inputs = {cfg.input.rover, cfg.input.base};
  auto writer = makeSolutionWriter(file, info);
  pipeline::RunStats st;
  if (r.mode == "spp") st = pipeline::runSpp(cfg, in, *writer);
  else if (r.mode == "rtk") st = pipeline::runRtk(cfg, in, *writer);
  else st = pipeline::runRtkIns(cfg, in, pipeline::loadInsInputs(cfg, diag), *writer);
  writer->finish();
  writer.reset();
  Row row{r, {}, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), st.solutions};
  // spp and rtk solve for the antenna; the fused modes for the body origin, like the truth.
  std::vector<SolutionEpoch> truth = truth_body;
  if (r.mode == "spp" || r.mode == "rtk") moveTruthToLeverArm(truth, lever_b);
  const std::vector<SolutionEpoch> sol = readTrajectory(file, diag);
  const MatchResult match = matchToTruth(sol, truth);
  row.m = computeMetrics(match);
  writePlots(out_dir + "/plots_" + stem, sol, truth, match);
  return row;
}

std::string cell(double v, const char* fmt_spec = "{:.3f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmt_spec), v) : std::string("-");
}

void writeReports(const std::string& dir, const DemoArgs& a, const std::vector<Row>& rows) {
  std::ofstream md(dir + "/report.md");
  md << fmt::format("# canyon demo: {} scenario, {:.0f} s, seed {}\n\n", a.scenario, a.duration_s, a.seed);
  md << "| run | epochs | availability % | fix % | wrong-fix % | hRMS m | 3D RMS m | 3D95 m | max m | time s |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  JsonWriter j;
  j.beginObject().value("scenario", a.scenario).value("duration_s", a.duration_s).value("seed", a.seed);
  j.beginArray("runs");
  for (const Row& r : rows) {
    const auto& m = r.m.all;
    md << fmt::format("| {} | {} | {:.1f} | {:.1f} | {} | {} | {} | {} | {} | {:.1f} |\n", r.run.label, m.epochs,
                      100.0 * m.availability, 100.0 * m.fix_rate, cell(100.0 * m.wrong_fix_rate, "{:.1f}"),
                      cell(m.error.rms_h), cell(m.error.rms_3d), cell(m.error.p95_3d), cell(m.error.max_3d),
                      r.seconds);
    j.beginObject().value("run", r.run.label).value("mode", r.run.mode).value("stochastic", r.run.stochastic);
    j.value("epochs", m.epochs).value("availability", m.availability).value("fix_rate", m.fix_rate);
    j.value("wrong_fix_rate", m.wrong_fix_rate).value("rms_h_m", m.error.rms_h).value("rms_3d_m", m.error.rms_3d);
    j.value("p95_3d_m", m.error.p95_3d).value("max_3d_m", m.error.max_3d).value("seconds", r.seconds).endObject();
  }
  j.endArray().endObject();
  for (const char* p : kPending) md << fmt::format("| {} | not in this build | | | | | | | | |\n", p);
  std::ofstream(dir + "/report.json") << j.str();
}

int runDemo(const DemoArgs& a) {
  fs::create_directories(a.out);
  const std::string dataset = a.out + "/dataset";
  sim::Scenario s = sim::resolveScenario(a.scenario);
  s.duration_s = a.duration_s;
  std::fprintf(stderr, "canyon demo: simulating %s, %.0f s, seed %llu into %s\n", s.name.c_str(), a.duration_s,
               static_cast<unsigned long long>(a.seed), dataset.c_str());
  std::unique_ptr<Progress> bar;
  std::string stage_now;
  sim::simulate(s, a.seed, dataset, [&](const std::string& stage, double fraction) {
    if (stage != stage_now) {
      bar = std::make_unique<Progress>("canyon demo: " + stage, 1000);
      stage_now = stage;
    }
    bar->update(static_cast<std::size_t>(fraction * 1000.0));
  });
  bar.reset();
  Diagnostics diag;
  const std::vector<SolutionEpoch> truth = readTrajectory(dataset + "/truth.csv", diag);
  const Eigen::Vector3d lever = config::readCalibration(dataset + "/calib.yaml").lever_arm_b;

  std::vector<Row> rows;
  for (const Run& r : kRuns) {
    std::fprintf(stderr, "canyon demo: solving %s\n", r.label.c_str());
    rows.push_back(solveAndScore(r, dataset, a.out, truth, lever));
  }
  writeReports(a.out, a, rows);

  std::printf("canyon demo: %s scenario, %.0f s, seed %llu (truth: %s/truth.csv)\n", s.name.c_str(), a.duration_s,
              static_cast<unsigned long long>(a.seed), dataset.c_str());
  std::printf("%-44s %7s %7s %6s %7s %8s %9s %9s %8s %7s\n", "run", "epochs", "avail%", "fix%", "wrong%", "hRMS[m]",
              "3DRMS[m]", "3D95[m]", "max[m]", "time[s]");
  for (const Row& r : rows) {
    const auto& m = r.m.all;
    std::printf("%-44s %7zu %7.1f %6.1f %7s %8s %9s %9s %8s %7.1f\n", r.run.label.c_str(), m.epochs,
                100.0 * m.availability, 100.0 * m.fix_rate, cell(100.0 * m.wrong_fix_rate, "{:.1f}").c_str(),
                cell(m.error.rms_h).c_str(), cell(m.error.rms_3d).c_str(), cell(m.error.p95_3d).c_str(),
                cell(m.error.max_3d).c_str(), r.seconds);
  }
  for (const char* p : kPending) std::printf("%-44s (needs rtk-ins-vision: not in this build)\n", p);
  std::printf("Report: %s/report.md, report.json; plots: %s/plots_*/\n", a.out.c_str(), a.out.c_str());
  return kExitOk;
}

}  // namespace

Command addDemoCommand(CLI::App& root) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* c = root.add_subcommand("demo", "Simulate the urban canyon, solve it with every mode, print the comparison");
  c->add_option("--out", a->out, "folder for the dataset, solutions, report and plots (default out/demo)");
  c->add_option("--scenario", a->scenario, "built-in scenario or YAML file (default urban-canyon)");
  c->add_option("--duration", a->duration_s, "simulated seconds (default 120)")->check(CLI::Range(1.0, 3600.0));
  c->add_option("--seed", a->seed, "seed of the sensor noise (default 1)");
  return {c, [a] { return runDemo(*a); }};
}

}  // namespace canyon::app
