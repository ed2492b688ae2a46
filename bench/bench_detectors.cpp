// Keyframes per second of each detector backend on bus.jpg resized to 752x480 (the EuRoC /
// KITTI-like frame size the front-end feeds it). items_per_second = keyframes per second of
// the whole detect() call; forward_ms = the network forward alone. Skipped when the shared
// models or images are absent.
//
//   build-det/bench/bench_detectors [--benchmark_min_time=2] [--benchmark_filter=nanodet]
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/data_paths.h"
#include "vision/detector.h"

namespace {

struct Backend {
  const char* name;
  const char* path;  // relative to the models root
};

const Backend kBackends[] = {
    {"yolo_fastest_1.1", "yolo-fastest-1.1_coco/yolo-fastest-1.1.cfg"},
    {"yolo_fastest_1.1_xl", "yolo-fastest-1.1_coco/yolo-fastest-1.1-xl.cfg"},
    {"fastestdet_512", "fastestdet_coco/FastestDet_512_hpc203.onnx"},
    {"fastestdet_352", "fastestdet_coco/FastestDet_352_orig.onnx"},
    {"nanodet_m_320", "nanodet-m_coco/nanodet-m_320.onnx"},
    {"nanodet_m_416", "nanodet-m_coco/nanodet-m_416.onnx"},
    {"yolox_nano_416", "yolox-nano_coco/yolox_nano_416.onnx"},
    {"enet_cityscapes", "enet_cityscapes/enet_cityscapes_640x320_cpu.net"},
};

cv::Mat keyframe() {
  const auto data = canyon::dataRoot(CANYON_SOURCE_DIR);
  if (!data) return {};
  const cv::Mat bus = cv::imread((*data / "camera/street_images/bus.jpg").string(), cv::IMREAD_COLOR);
  if (bus.empty()) return {};
  cv::Mat frame;
  cv::resize(bus, frame, cv::Size(752, 480), 0.0, 0.0, cv::INTER_AREA);
  return frame;
}

void BM_Detector(benchmark::State& state, const Backend& b) {
  const auto models = canyon::modelsRoot(CANYON_SOURCE_DIR);
  const cv::Mat frame = keyframe();
  if (!models || frame.empty()) {
    state.SkipWithError("skipped: data not found");
    return;
  }
  canyon::vision::DetectorOptions o;
  o.model_path = (*models / b.path).string();
  std::unique_ptr<canyon::vision::Detector> det;
  try {
    det = canyon::vision::makeDetector(o);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  double forward_ms = 0.0;
  std::size_t dynamic = 0;
  for (auto _ : state) {
    const auto r = det->detect(frame);
    forward_ms += r.forward_ms;
    dynamic = 0;
    for (const auto& d : r.detections) dynamic += d.dynamic_class ? 1u : 0u;
    benchmark::DoNotOptimize(r.mask.data);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["forward_ms"] = forward_ms / static_cast<double>(state.iterations());
  state.counters["dynamic_objects"] = static_cast<double>(dynamic);
}

}  // namespace

int main(int argc, char** argv) {
  for (const Backend& b : kBackends)
    benchmark::RegisterBenchmark((std::string("BM_Detector/") + b.name).c_str(), BM_Detector, b)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();  // keyframes per wall-clock second; OpenCV runs the forward on its own threads
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
