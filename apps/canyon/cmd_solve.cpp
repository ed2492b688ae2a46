// canyon solve: positioning from rover (and base) observations; see docs/cli.md.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <optional>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "apps/canyon/summary.h"
#include "pipeline/solve_config.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_rtk.h"
#include "pipeline/run_rtk_ins.h"
#include "pipeline/run_spp.h"
#include "solution/writers.h"

namespace canyon::app {
namespace {

struct SolveArgs {
  std::string mode, config_file, preset, rover, base, base_pos, imu, camera, dataset, out, summary, events;
  std::vector<std::string> nav, sets;
  std::string systems, stochastic, detector;
  double elevation_mask = -1.0;
  bool print_config = false, strict = false;
};

// Applies defaults < preset < file < --set < explicit flags, in that order.
void buildConfig(const SolveArgs& a, const CLI::App& cmd, pipeline::SolveConfig& cfg, config::Registry& reg) {
  cfg.bind(reg);
  // The preset named on the command line wins over one named in the file, but the preset's values
  // must still sit below the file's, so find the preset name first and apply it before the file.
  std::string preset = cfg.preset;
  if (!a.config_file.empty()) {
    pipeline::SolveConfig probe;
    config::Registry probe_reg;
    probe.bind(probe_reg);
    probe_reg.applyYamlFile(a.config_file);
    preset = probe.preset;
  }
  if (!a.preset.empty()) preset = a.preset;
  for (const auto& kv : pipeline::presetAssignments(preset)) reg.setAssignment(kv);
  if (!a.config_file.empty()) reg.applyYamlFile(a.config_file);
  for (const auto& s : a.sets) reg.setAssignment(s);
  cfg.preset = preset;
  if (cmd.count("--mode")) reg.set("mode", a.mode);
  if (!a.rover.empty()) cfg.input.rover = a.rover;
  if (!a.base.empty()) cfg.input.base = a.base;
  if (!a.nav.empty()) cfg.input.nav = a.nav;
  if (!a.base_pos.empty()) cfg.input.base_pos = a.base_pos;
  if (!a.imu.empty()) cfg.input.imu = a.imu;
  if (!a.camera.empty()) cfg.input.camera = a.camera;
  if (!a.dataset.empty()) cfg.input.dataset = a.dataset;
  if (!a.systems.empty()) reg.set("gnss.systems", a.systems);
  if (a.elevation_mask >= 0.0) cfg.elevation_mask_deg = a.elevation_mask;
  if (!a.stochastic.empty()) reg.set("gnss.stochastic", a.stochastic);
  if (!a.detector.empty()) cfg.detector = a.detector;
  if (a.strict) cfg.strict = true;
  cfg.applyDataset();
  cfg.validate();
}

int runSolve(const SolveArgs& a, const CLI::App& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::SolveConfig cfg;
  config::Registry reg;
  buildConfig(a, cmd, cfg, reg);
  if (a.print_config) {
    std::cout << "# canyon solve: effective configuration (key: value  # [unit] meaning)\n" << reg.dump();
    return kExitOk;
  }
  if (a.out.empty()) throw UsageError("--out FILE is required");
  if (cfg.mode != "spp" && cfg.mode != "rtk" && cfg.mode != "rtk-ins")
    throw UsageError(fmt::format("mode '{}' is not available in this build yet (available: spp, rtk, rtk-ins)", cfg.mode));
  if (!formatForPath(a.out)) throw UsageError(fmt::format("--out {}: unknown extension (use .pos, .csv, .nmea or .tum)", a.out));

  Diagnostics diag(cfg.strict);
  diag.setSink([](const Warning& w) { std::fprintf(stderr, "canyon: warning: %s\n", w.toString().c_str()); });
  const pipeline::GnssInputs in = pipeline::loadGnssInputs(cfg, diag);
  std::optional<pipeline::InsInputs> ins;
  if (cfg.mode == "rtk-ins") ins = pipeline::loadInsInputs(cfg, diag);

  SolutionInfo info;
  info.mode = cfg.mode;
  info.inputs = {cfg.input.rover};
  if (cfg.mode != "spp") info.inputs.push_back(cfg.input.base);
  if (ins) info.inputs.push_back(cfg.input.imu);
  for (const auto& n : cfg.input.nav) info.inputs.push_back(n);
  info.elevation_mask_deg = cfg.elevation_mask_deg;
  info.systems = reg.get("gnss.systems");
  auto writer = makeSolutionWriter(a.out, info);
  pipeline::RunStats st = cfg.mode == "spp" ? pipeline::runSpp(cfg, in, *writer)
                           : ins             ? pipeline::runRtkIns(cfg, in, *ins, *writer)
                                             : pipeline::runRtk(cfg, in, *writer);
  st.warnings = diag.count();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%s\n", summaryLine("solve", cfg.mode, st).c_str());
  if (!a.summary.empty()) writeSummaryJson(a.summary, cfg, reg, st);
  if (!a.events.empty()) writeEventsCsv(a.events, st);
  return kExitOk;
}

}  // namespace

Command addSolveCommand(CLI::App& root) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* c = root.add_subcommand("solve", "Compute positions from GNSS (and IMU/camera) data");
  c->add_option("--mode", args->mode, "spp|rtk|rtk-ins|rtk-ins-vision")
      ->check(CLI::IsMember({"spp", "rtk", "rtk-ins", "rtk-ins-vision"}));
  c->add_option("--config", args->config_file, "YAML configuration file")->check(CLI::ExistingFile);
  c->add_option("--rover", args->rover, "rover RINEX observations");
  c->add_option("--base", args->base, "reference-station RINEX observations");
  c->add_option("--base-pos", args->base_pos, "reference-station ECEF X,Y,Z in m");
  c->add_option("--nav", args->nav, "RINEX navigation file (repeatable)")->take_all();
  c->add_option("--imu", args->imu, "IMU CSV (EuRoC columns)");
  c->add_option("--camera", args->camera, "stereo image folder with calib.yaml");
  c->add_option("--dataset", args->dataset, "dataset folder (sets all inputs)");
  c->add_option("--out", args->out, "output file: .pos .csv .nmea .tum");
  c->add_option("--systems", args->systems, "constellations, e.g. G,R,E,C,J");
  c->add_option("--elevation-mask", args->elevation_mask, "elevation mask, deg (default 10)");
  c->add_option("--stochastic", args->stochastic, "elevation|cmp")->check(CLI::IsMember({"elevation", "cmp"}));
  c->add_option("--detector", args->detector, "none|oracle|PATH");
  c->add_option("--preset", args->preset, "vehicle|pedestrian|static")
      ->check(CLI::IsMember(pipeline::presetNames()));
  c->add_option("--set", args->sets, "KEY=VALUE configuration override (repeatable)");
  c->add_option("--summary", args->summary, "write a JSON summary of the run");
  c->add_option("--events", args->events, "rtk modes: write the estimator's events (window restarts, dropped epochs, each gated satellite and outlier signal) as CSV");
  c->add_flag("--print-config", args->print_config, "print the effective configuration and exit");
  c->add_flag("--strict", args->strict, "treat warnings about damaged input as errors (exit 3)");
  return {c, [args, c] { return runSolve(*args, *c); }};
}

}  // namespace canyon::app
