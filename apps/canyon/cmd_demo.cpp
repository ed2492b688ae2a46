// canyon demo: the built-in default job. Until the simulator lands (issue 4) it runs every
// available mode on the real data sets in $CANYON_DATA against their truth and prints the table.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <iostream>
#include <memory>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "common/data_paths.h"
#include "common/geodesy.h"
#include "eval/matching.h"
#include "eval/metrics.h"
#include "pipeline/gnss_inputs.h"
#include "pipeline/run_rtk.h"
#include "pipeline/run_spp.h"
#include "solution/readers.h"
#include "solution/writers.h"

namespace canyon::app {
namespace {

struct DemoCase {
  std::string name, mode, rover, base;
  std::vector<std::string> nav;
  std::string truth_file;        // or
  std::string truth_point;       // LAT,LON,H
  std::string base_pos;          // X,Y,Z
  std::string preset = "vehicle";
  std::vector<std::string> systems;
};

std::string readFirstLine(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string s;
  std::getline(f, s);
  for (char& c : s)
    if (c == ' ' || c == '\t') c = ',';
  return s;
}

std::string ecefText(const std::string& llh) {
  const Eigen::Vector3d p = parseTruthPoint(llh);
  return fmt::format("{:.4f},{:.4f},{:.4f}", p.x(), p.y(), p.z());
}

std::vector<DemoCase> cases(const std::filesystem::path& d) {
  std::vector<DemoCase> c;
  const auto hk = d / "gnss/urbannav_hk_tst_20190428_rover_only";
  const auto st = d / "gnss/matrtklib_static_septentrio_2024";
  const auto gn = d / "gnss/rtklib_geonet_0759_3040_2005";
  c.push_back({"Hong Kong urban canyon", "spp", hk / "COM3_190428_124409.obs", "",
               {hk / "hksc1180.19n", hk / "hksc1180.19b"}, hk / "groundTruth_TST.csv", "", "", "vehicle", {}});
  const std::string rover_llh = readFirstLine(st / "rover_position.txt");
  const std::string base_xyz = ecefText(readFirstLine(st / "base_position.txt"));
  c.push_back({"Septentrio static, 1 m", "spp", st / "rover.obs", "", {st / "base.nav"}, "", rover_llh, "", "vehicle", {}});
  c.push_back({"Septentrio static, 1 m", "rtk", st / "rover.obs", st / "base.obs", {st / "base.nav"}, "", rover_llh,
               base_xyz, "vehicle", {}});
  c.push_back({"GEONET 0759-3040, 3.3 km", "spp", gn / "07590920.05o", "", {gn / "07590920.05n"}, "", "", "", "vehicle", {}});
  c.push_back({"GEONET 0759-3040, 3.3 km", "rtk", gn / "07590920.05o", gn / "30400920.05o", {gn / "30400920.05n"}, "",
               "", "", "vehicle", {}});
  return c;
}

int runDemo(const std::string& out_dir) {
  const auto data = dataRoot();
  if (!data) {
    std::fprintf(stderr,
                 "canyon demo: data not found: set CANYON_DATA to the shared data folder (default ../shared/data).\n"
                 "The simulator-based demo comes with issue 4.\n");
    return kExitFailure;
  }
  std::filesystem::create_directories(out_dir);
  std::printf("%-28s %-5s %8s %8s %9s %9s %9s %9s %8s\n", "data set", "mode", "epochs", "fix%", "hRMS[m]", "h95[m]",
              "3DRMS[m]", "3D95[m]", "time[s]");
  for (const DemoCase& dc : cases(*data)) {
    pipeline::SolveConfig cfg;
    config::Registry reg;
    cfg.bind(reg);
    for (const auto& kv : pipeline::presetAssignments(dc.preset)) reg.setAssignment(kv);
    cfg.mode = dc.mode;
    cfg.input.rover = dc.rover;
    cfg.input.base = dc.base;
    cfg.input.nav = dc.nav;
    cfg.input.base_pos = dc.base_pos;
    const auto t0 = std::chrono::steady_clock::now();
    Diagnostics diag;
    const pipeline::GnssInputs in = pipeline::loadGnssInputs(cfg, diag);
    const std::string out_file = fmt::format("{}/{}_{}.pos", out_dir, std::filesystem::path(dc.rover).stem().string(), dc.mode);
    SolutionInfo info;
    info.mode = dc.mode;
    info.inputs = {dc.rover};
    auto writer = makeSolutionWriter(out_file, info);
    const pipeline::RunStats st = dc.mode == "spp" ? pipeline::runSpp(cfg, in, *writer) : pipeline::runRtk(cfg, in, *writer);
    writer.reset();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto sol = readTrajectory(out_file, diag);
    MatchResult m;
    if (!dc.truth_file.empty()) m = matchToTruth(sol, readTrajectory(dc.truth_file, diag));
    else if (!dc.truth_point.empty()) m = matchToPoint(sol, parseTruthPoint(dc.truth_point));
    if (m.errors.empty()) {
      std::printf("%-28s %-5s %8zu %8.1f %9s %9s %9s %9s %8.2f\n", dc.name.c_str(), dc.mode.c_str(), st.solutions,
                  100.0 * st.fixRate(), "-", "-", "-", "-", secs);
      continue;
    }
    const EvalMetrics em = computeMetrics(m);
    std::printf("%-28s %-5s %8zu %8.1f %9.3f %9.3f %9.3f %9.3f %8.2f\n", dc.name.c_str(), dc.mode.c_str(),
                em.all.epochs, 100.0 * em.all.fix_rate, em.all.error.rms_h, em.all.error.p95_h, em.all.error.rms_3d,
                em.all.error.p95_3d, secs);
  }
  std::printf("(GEONET has no published truth here: no errors are shown for it. Solutions in %s.)\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace

Command addDemoCommand(CLI::App& root) {
  auto out = std::make_shared<std::string>("out/demo");
  CLI::App* c = root.add_subcommand("demo", "Run the built-in demonstration and print the comparison table");
  c->add_option("--out", *out, "folder for solutions and reports (default out/demo)");
  return {c, [out] { return runDemo(*out); }};
}

}  // namespace canyon::app
