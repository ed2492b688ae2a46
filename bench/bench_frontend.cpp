// Front-end throughput on 752x480 stereo (the EuRoC/paper camera size). Frames come from the
// KITTI stereo pair scaled to 480 rows (1584x480) and cropped to 752 columns; the crop window
// slides 3 px per frame back and forth, so that tracking sees continuous motion on real image
// content and the stereo pair stays rectified. The argument is OpenCV's thread count (1: one
// core; 0: OpenCV's default); CPU time is the whole process's, so on a loaded machine the
// 1-thread CPU time per frame is the load-independent cost. Run:
//   build-fe/bench/bench_frontend --benchmark_min_time=5
#include <benchmark/benchmark.h>

#include <filesystem>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/data_paths.h"
#include "vision/frontend.h"
#include "vision/kitti_calib.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

struct BenchData {
  std::vector<StereoFrame> frames;
  CameraModel cam;
  double baseline_m = 0.0;
};

const BenchData* loadData() {
  static const std::optional<BenchData> data = []() -> std::optional<BenchData> {
    const auto root = dataRoot(CANYON_SOURCE_DIR);
    if (!root) return std::nullopt;
    const auto dir = *root / "camera/kitti_odometry00";
    const cv::Mat l = cv::imread((dir / "stereo_left.png").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat r = cv::imread((dir / "stereo_right.png").string(), cv::IMREAD_GRAYSCALE);
    if (l.empty() || r.empty()) return std::nullopt;
    const auto k = readKittiCalibration((dir / "calib.txt").string(), l.cols, l.rows);
    const double s = 480.0 / l.rows;
    cv::Mat ls, rs;
    cv::resize(l, ls, cv::Size(), s, s, cv::INTER_AREA);
    cv::resize(r, rs, cv::Size(), s, s, cv::INTER_AREA);
    constexpr int kX0 = 300, kStep = 3, kHalf = 40;  // 80 frames: out and back
    BenchData d;
    d.cam = CameraModel(752, 480, k.left.fx * s, k.left.fy * s, k.left.cx * s - kX0, k.left.cy * s,
                        DistortionModel::kNone, {});
    d.baseline_m = k.baseline_m;
    for (int i = 0; i < 2 * kHalf; ++i) {
      const int x = kX0 + kStep * (i < kHalf ? i : 2 * kHalf - 1 - i);
      StereoFrame f;
      f.index = static_cast<std::size_t>(i);
      f.stamp_ns = i * 50'000'000LL;
      f.left = ls(cv::Rect(x, 0, 752, 480)).clone();
      f.right = rs(cv::Rect(x, 0, 752, 480)).clone();
      d.frames.push_back(f);
    }
    return d;
  }();
  return data ? &*data : nullptr;
}

void runFrontend(benchmark::State& state, bool stereo) {
  const BenchData* d = loadData();
  if (!d) {
    state.SkipWithError("data not found");
    return;
  }
  const int threads_before = cv::getNumThreads();
  if (state.range(0) > 0) cv::setNumThreads(static_cast<int>(state.range(0)));
  Eigen::Isometry3d T_c0_c1 = Eigen::Isometry3d::Identity();
  T_c0_c1.translation().x() = d->baseline_m;
  FrontendOptions o;  // defaults: 200 features, 8x5 grid, 21 px LK window, 3 levels
  Frontend fe(d->cam, stereo ? std::optional<CameraModel>(d->cam) : std::nullopt, T_c0_c1, o);
  std::size_t i = 0;
  double features = 0, matches = 0, track_ms = 0, stereo_ms = 0, filter_ms = 0;
  int64_t frames = 0;
  for (auto _ : state) {
    StereoFrame f = d->frames[i++ % d->frames.size()];
    if (!stereo) f.right = cv::Mat();
    const FrontendFrame out = fe.process(f);
    benchmark::DoNotOptimize(out.features.data());
    features += static_cast<double>(out.features.size());
    matches += out.stereo_matches;
    track_ms += out.timing.track_ms;
    stereo_ms += out.timing.stereo_ms;
    filter_ms += out.timing.filter_ms;
    ++frames;
  }
  state.SetItemsProcessed(frames);  // items/s = frames per second
  const auto n = static_cast<double>(std::max<int64_t>(frames, 1));
  state.counters["features"] = features / n;
  state.counters["stereo_matches"] = matches / n;
  state.counters["track_ms"] = track_ms / n;
  state.counters["stereo_ms"] = stereo_ms / n;
  state.counters["filter_ms"] = filter_ms / n;
  cv::setNumThreads(threads_before);
}

void BM_FrontendStereo752x480(benchmark::State& state) { runFrontend(state, true); }
void BM_FrontendMono752x480(benchmark::State& state) { runFrontend(state, false); }

}  // namespace

BENCHMARK(BM_FrontendStereo752x480)->Arg(1)->Arg(0)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrontendMono752x480)->Arg(1)->Arg(0)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
