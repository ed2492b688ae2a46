// Real-time factor of --mode rtk and --mode rtk-ins (issue 5: >= 20x for rtk-ins at 200 Hz IMU,
// 10 Hz GNSS), one core.
//
//   bench_rtk_ins [DIR] [--duration S] [--keep] [--set KEY=VALUE ...]
//
// Without DIR the built-in urban-canyon scenario is simulated (seed 1, S seconds, default 60;
// camera at 0.1 Hz so that few images are rendered) into a temporary folder. The inputs are
// loaded once (not timed); each mode then runs the pipeline (pipeline::runRtk / runRtkIns) into a
// null SolutionWriter. Prints data seconds, wall seconds and data/wall for each mode. --set
// overrides a setting in both modes, as `canyon solve --set` does (to time one option's cost).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/diagnostics.h"
#include "config/registry.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_rtk.h"
#include "pipeline/run_rtk_ins.h"
#include "pipeline/solve_config.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "solution/writers.h"

using namespace canyon;

namespace {

class NullWriter : public SolutionWriter {
 public:
  void write(const SolutionEpoch&) override { ++n; }
  std::size_t n = 0;
};

pipeline::SolveConfig configFor(const std::string& dir, const std::string& mode, const std::vector<std::string>& sets,
                                config::Registry& reg) {
  pipeline::SolveConfig cfg;
  cfg.bind(reg);
  for (const auto& kv : pipeline::presetAssignments(cfg.preset)) reg.setAssignment(kv);
  for (const auto& kv : sets) reg.setAssignment(kv);
  reg.set("mode", mode);
  cfg.input.dataset = dir;
  cfg.applyDataset();
  cfg.validate();
  return cfg;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(int argc, char** argv) {
  std::string dir;
  double duration = 60.0;
  bool keep = false;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--keep") keep = true;
    else if (a == "--set" && i + 1 < argc) sets.emplace_back(argv[++i]);
    else if (a == "-h" || a == "--help") {
      std::printf("usage: bench_rtk_ins [DIR] [--duration S] [--keep] [--set KEY=VALUE ...]\n");
      return 0;
    } else dir = a;
  }
  bool simulated = false;
  if (dir.empty()) {
    dir = (std::filesystem::temp_directory_path() / "bench_rtk_ins_uc").string();
    std::filesystem::remove_all(dir);
    sim::Scenario s = sim::scenarioByName("urban-canyon");
    s.duration_s = duration;
    s.camera.rate_hz = 0.1;
    const auto t0 = std::chrono::steady_clock::now();
    sim::simulate(s, 1, dir, {});
    std::printf("simulated urban-canyon %.0f s (camera 0.1 Hz) into %s in %.1f s\n", duration, dir.c_str(), seconds(t0));
    simulated = true;
  }

  for (const std::string mode : {"rtk", "rtk-ins"}) {
    config::Registry reg;
    const pipeline::SolveConfig cfg = configFor(dir, mode, sets, reg);
    Diagnostics diag(false);
    const pipeline::GnssInputs in = pipeline::loadGnssInputs(cfg, diag);
    std::optional<pipeline::InsInputs> ins;
    if (mode == "rtk-ins") ins = pipeline::loadInsInputs(cfg, diag);
    const auto& ep = in.rover.epochs;
    const double data_s = ep.size() > 1 ? ep.back().time - ep.front().time : 0.0;
    NullWriter w;
    const auto t0 = std::chrono::steady_clock::now();
    const pipeline::RunStats st = ins ? pipeline::runRtkIns(cfg, in, *ins, w) : pipeline::runRtk(cfg, in, w);
    const double wall = seconds(t0);
    std::size_t fixed = st.by_quality.size() > 1 ? st.by_quality[1] : 0;
    std::printf("%-8s %zu epochs, %zu solutions (%zu fixed), data %.1f s, wall %.2f s, real-time factor %.1fx\n",
                mode.c_str(), st.epochs, st.solutions, fixed, data_s, wall, wall > 0 ? data_s / wall : 0.0);
  }
  if (simulated && !keep) std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a bad --set, an unreadable DIR
    std::fprintf(stderr, "bench_rtk_ins: %s\n", e.what());
    return 2;
  }
}
