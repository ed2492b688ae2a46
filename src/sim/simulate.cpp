#include "sim/simulate.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "common/diagnostics.h"
#include "sim/gnss_dataset.h"
#include "sim/world.h"

namespace canyon::sim {

void simulate(const Scenario& scenario, uint64_t seed, const std::string& out_dir, ProgressFn progress,
              SimulationSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  if (const std::string err = scenario.validate(); !err.empty()) throw InputError("scenario", 0, "scenario: " + err);
  auto report = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  std::filesystem::create_directories(out_dir);

  report("world", 0.0);
  const World world = buildWorld(scenario, seed);
  report("world", 1.0);

  writeScenarioFile(world, out_dir);
  writeCalibrationFile(world, out_dir);
  report("imu", 0.0);
  writeImu(world, out_dir);
  report("imu", 1.0);
  writeTruth(world, out_dir);
  report("truth", 1.0);

  // GNSS: DIR/gnss/ (rover.obs, base.obs, nav.rnx, sky.csv), gnss_dataset.h.
  report("gnss", 0.0);
  const GnssStats gnss = writeGnss(world, out_dir, progress);
  report("gnss", 1.0);

  const CameraStats cams = writeCameras(world, out_dir, progress);
  if (summary) {
    summary->imu_samples = static_cast<std::size_t>(std::llround(scenario.duration_s * scenario.imu.rate_hz));
    summary->truth_rows = static_cast<std::size_t>(std::llround(scenario.duration_s * kTruthRate_hz));
    summary->objects = world.traffic.objects().size();
    summary->cameras = cams;
    summary->gnss = gnss;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
}

}  // namespace canyon::sim
