#pragma once
// `canyon simulate`: builds the world of a scenario and writes a complete dataset folder
// (layout in dataset_writer.h and docs/simulator.md). The same scenario and seed give
// byte-identical files. The seed drives the sensor noise (IMU, image noise, GNSS); the world
// itself (city, route, traffic) comes from the seeds inside the scenario.
#include <cstdint>
#include <string>

#include "sim/dataset_writer.h"
#include "sim/gnss_dataset.h"
#include "sim/scenario.h"

namespace canyon::sim {

struct SimulationSummary {
  std::size_t imu_samples = 0;
  std::size_t truth_rows = 0;
  std::size_t objects = 0;   ///< traffic objects in the world
  CameraStats cameras;
  GnssStats gnss;
  double seconds = 0.0;      ///< wall time of the whole run
};

/// Writes everything into out_dir (created if needed). progress may be empty. Throws
/// InputError / std::invalid_argument for scenarios that cannot be built or files that cannot
/// be written.
void simulate(const Scenario& scenario, uint64_t seed, const std::string& out_dir, ProgressFn progress,
              SimulationSummary* summary = nullptr);

}  // namespace canyon::sim
