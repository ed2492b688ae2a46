// Wall time of `canyon simulate` for a five-minute urban-canyon dataset with stereo frames at
// 10 Hz (issue 4: "written in a few minutes on this 2-core machine").
//
//   bench_simulate [--duration S] [--camera-hz F] [--out DIR] [--keep]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/scenario.h"
#include "sim/simulate.h"

using namespace canyon;

int main(int argc, char** argv) {
  double duration = 300.0, camera_hz = 10.0;
  std::string out = (std::filesystem::temp_directory_path() / "bench_simulate_uc").string();
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--camera-hz" && i + 1 < argc) camera_hz = std::atof(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--keep") keep = true;
    else {
      std::printf("usage: bench_simulate [--duration S] [--camera-hz F] [--out DIR] [--keep]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  std::filesystem::remove_all(out);
  sim::Scenario s = sim::scenarioByName("urban-canyon");
  s.duration_s = duration;
  s.camera.rate_hz = camera_hz;
  sim::SimulationSummary sum;
  const auto t0 = std::chrono::steady_clock::now();
  sim::simulate(s, 1, out, {}, &sum);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("urban-canyon %.0f s, camera %.1f Hz: %zu stereo frames, %zu IMU samples, %zu rover epochs; wall %.1f s "
              "(%.2fx real time)\n",
              duration, camera_hz, sum.cameras.frames, sum.imu_samples, sum.gnss.rover_epochs, wall, duration / wall);
  if (!keep) std::filesystem::remove_all(out);
  return 0;
}
