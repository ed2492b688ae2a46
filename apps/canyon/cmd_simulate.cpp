// canyon simulate: writes a dataset folder from a scenario; see docs/cli.md and docs/simulator.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "common/diagnostics.h"
#include "common/progress.h"
#include "sim/scenario_yaml.h"
#include "sim/simulate.h"

namespace canyon::app {
namespace {

struct SimulateArgs {
  std::string scenario = "urban-canyon", out;
  uint64_t seed = 1;
  double duration_s = 0.0;
  bool has_duration = false;
};

int runSimulate(const SimulateArgs& a) {
  sim::Scenario s = sim::resolveScenario(a.scenario);  // UsageError (unknown name) / InputError (bad file)
  if (a.has_duration) {
    if (!(a.duration_s > 0.0 && a.duration_s <= 86400.0)) throw UsageError("--duration must be in (0, 86400] s");
    s.duration_s = a.duration_s;
  }
  // One progress line per stage; Progress draws only when stderr is a terminal.
  std::map<std::string, std::unique_ptr<Progress>> bars;
  auto progress = [&](const std::string& stage, double f) {
    auto& bar = bars[stage];
    if (!bar) bar = std::make_unique<Progress>("canyon simulate: " + stage, 1000);
    bar->update(static_cast<std::size_t>(f * 1000.0 + 0.5));
    if (f >= 1.0) bar->finish();
  };
  sim::SimulationSummary sum;
  try {
    sim::simulate(s, a.seed, a.out, progress, &sum);
  } catch (const std::invalid_argument& e) {
    // buildWorld: a scenario whose geometry cannot be built (waypoints too close for the turns...).
    throw InputError(a.scenario, 0, std::string("scenario cannot be built: ") + e.what());
  }
  bars.clear();
  const sim::GnssStats& g = sum.gnss;
  std::fprintf(stderr,
               "canyon simulate: %s, seed %llu, %.0f s: GNSS %zu rover / %zu base epochs, %zu satellites, "
               "%.1f above the mask (LOS %.0f %%, NLOS %.0f %%, blocked %.0f %%), %.1f tracked; %zu stereo frames, "
               "%zu IMU samples; wrote %s/{scenario.yaml,calib.yaml,truth.csv,imu0,cam0,cam1,labels,gnss} in %.1f s\n",
               s.name.c_str(), static_cast<unsigned long long>(a.seed), s.duration_s, g.rover_epochs, g.base_epochs,
               g.satellites, g.mean_above_mask, 100.0 * g.los_share, 100.0 * g.nlos_share, 100.0 * g.blocked_share,
               g.mean_tracked, sum.cameras.frames, sum.imu_samples, a.out.c_str(), sum.seconds);
  return kExitOk;
}

}  // namespace

Command addSimulateCommand(CLI::App& root) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* c = root.add_subcommand("simulate", "Simulate a GNSS / IMU / stereo-camera dataset folder");
  c->add_option("--scenario", args->scenario, "built-in scenario (urban-canyon, open-sky, tunnel, dense-traffic) or YAML file");
  c->add_option("--seed", args->seed, "seed of the sensor noise (default 1)");
  c->add_option_function<double>(
      "--duration",
      [args](double d) {
        args->duration_s = d;
        args->has_duration = true;
      },
      "length in seconds (overrides the scenario's duration_s)");
  c->add_option("--out", args->out, "output folder")->required();
  return {c, [args] { return runSimulate(*args); }};
}

}  // namespace canyon::app
