// Prints the "Detectors" table of docs/vision.md: for every staged model, what it finds on the
// three reference images (bus.jpg, KITTI 00 left frame, Cityscapes Frankfurt frame) with the
// default options, and the forward / whole-detect() time per image on this machine: the best
// of `runs` calls after a warm-up (the minimum, because the build machine is shared and the
// median mostly measures the other jobs), and the CPU time of one detect() confined to one
// thread, which other jobs on the machine barely change.
//
//   build-det/bench/detector_report [runs=7]
//
// Models and images come from canyon::modelsRoot / dataRoot ($CANYON_MODELS, $CANYON_DATA).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <time.h>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/data_paths.h"
#include "vision/detector.h"

namespace {

using canyon::vision::DetectionResult;

struct Model {
  const char* label;
  const char* path;  // relative to the models root
};

const Model kModels[] = {
    {"Yolo-Fastest 1.1", "yolo-fastest-1.1_coco/yolo-fastest-1.1.cfg"},
    {"Yolo-Fastest 1.1-xl", "yolo-fastest-1.1_coco/yolo-fastest-1.1-xl.cfg"},
    {"FastestDet 512", "fastestdet_coco/FastestDet_512_hpc203.onnx"},
    {"FastestDet 352", "fastestdet_coco/FastestDet_352_orig.onnx"},
    {"NanoDet-m 320", "nanodet-m_coco/nanodet-m_320.onnx"},
    {"NanoDet-m 416", "nanodet-m_coco/nanodet-m_416.onnx"},
    {"YOLOX-Nano 416", "yolox-nano_coco/yolox_nano_416.onnx"},
    {"ENet (regions)", "enet_cityscapes/enet_cityscapes_640x320_cpu.net"},
};

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double best(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }

/// "bus 1, person 3, car 2": counts of the dynamic classes, largest first.
std::string counts(const DetectionResult& r, const std::vector<std::string>& first) {
  std::map<std::string, int> n;
  for (const auto& d : r.detections)
    if (d.dynamic_class) ++n[d.class_name];
  std::string s;
  for (const auto& c : first) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", c, n.count(c) ? n[c] : 0), n.erase(c);
  for (const auto& [c, k] : n) s += fmt::format(", {} {}", c, k);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const auto models = canyon::modelsRoot(CANYON_SOURCE_DIR);
  const auto data = canyon::dataRoot(CANYON_SOURCE_DIR);
  if (!models || !data) {
    std::puts("skipped: data not found");
    return 0;
  }
  struct Image {
    const char* label;
    cv::Mat pixels;
    std::vector<std::string> first;
  };
  const auto cam = *data / "camera";
  std::vector<Image> images = {
      {"bus.jpg", cv::imread((cam / "street_images/bus.jpg").string(), cv::IMREAD_UNCHANGED), {"bus", "person"}},
      {"KITTI 00", cv::imread((cam / "kitti_odometry00/stereo_left.png").string(), cv::IMREAD_UNCHANGED), {"car", "person"}},
      {"Cityscapes", cv::imread((cam / "street_images/cityscapes_frankfurt_000000_001236_leftImg8bit.png").string(),
                                cv::IMREAD_UNCHANGED), {"car", "person"}},
  };
  for (const auto& im : images)
    if (im.pixels.empty()) {
      std::puts("skipped: data not found");
      return 0;
    }

  std::printf("| backend | bus.jpg (810x1080) | KITTI 00 left (1241x376, grey) | Cityscapes (2048x1024) | forward ms bus / KITTI / city | detect() ms bus / KITTI / city | detect() CPU ms, 1 thread | mask %% bus / KITTI / city |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Model& m : kModels) {
    canyon::vision::DetectorOptions o;
    o.model_path = (*models / m.path).string();
    std::unique_ptr<canyon::vision::Detector> det;
    try {
      det = canyon::vision::makeDetector(o);
    } catch (const std::exception& e) {
      std::printf("| %s | not run: %s |||||\n", m.label, e.what());
      continue;
    }
    std::string cells, fwd, tot, mask;
    for (const auto& im : images) {
      DetectionResult r = det->detect(im.pixels);  // warm-up and the counted result
      std::vector<double> f, t;
      for (int i = 0; i < runs; ++i) {
        const DetectionResult x = det->detect(im.pixels);
        f.push_back(x.forward_ms);
        t.push_back(x.total_ms);
      }
      cells += " " + counts(r, im.first) + " |";
      mask += fmt::format("{}{:.0f}", mask.empty() ? "" : " / ", 100.0 * cv::countNonZero(r.mask) / static_cast<double>(r.mask.total()));
      fwd += fmt::format("{}{:.0f}", fwd.empty() ? "" : " / ", best(f));
      tot += fmt::format("{}{:.0f}", tot.empty() ? "" : " / ", best(t));
    }
    // One thread: OpenCV then runs the whole forward in this thread, so its CPU clock counts
    // all the work and none of the waiting for a core.
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    std::string cpu;
    for (const auto& im : images) {
      std::vector<double> c;
      for (int i = 0; i < runs; ++i) {
        const double c0 = threadCpuMs();
        det->detect(im.pixels);
        c.push_back(threadCpuMs() - c0);
      }
      cpu += fmt::format("{}{:.0f}", cpu.empty() ? "" : " / ", best(c));
    }
    cv::setNumThreads(threads);
    std::printf("| %s |%s %s | %s | %s | %s |\n", m.label, cells.c_str(), fwd.c_str(), tot.c_str(), cpu.c_str(),
                mask.c_str());
    std::fflush(stdout);
  }

  // The KITTI frame (3.3:1) is the one image the default letterboxes for the stretching models;
  // for comparison, what they find when it is stretched into their square input as well.
  std::printf("\n| backend | KITTI 00 left, stretched (letterbox off) | KITTI 00 left, letterboxed |\n|---|---|---|\n");
  for (const Model& m : kModels) {
    std::string cells;
    for (const auto mode : {canyon::vision::LetterboxMode::kOff, canyon::vision::LetterboxMode::kOn}) {
      canyon::vision::DetectorOptions o;
      o.model_path = (*models / m.path).string();
      o.letterbox = mode;
      if (o.model_path.ends_with(".net")) continue;  // the segmenter tiles instead
      try {
        cells += " " + counts(canyon::vision::makeDetector(o)->detect(images[1].pixels), images[1].first) + " |";
      } catch (const std::exception& e) {
        cells += fmt::format(" not run: {} |", e.what());
      }
    }
    if (!cells.empty()) std::printf("| %s |%s\n", m.label, cells.c_str());
  }
  return 0;
}
