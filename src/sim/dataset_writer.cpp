#include "sim/dataset_writer.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"
#include "sim/camera_render.h"
#include "sim/imu_synth.h"
#include "sim/png_writer.h"
#include "sim/scenario_yaml.h"
#include "solution/readers.h"

namespace canyon::sim {
namespace fs = std::filesystem;
namespace {

std::ofstream openOut(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  if (!out) throw InputError(p.string(), 0, "cannot write");
  return out;
}

std::size_t sampleCount(double duration_s, double rate_hz) {
  return static_cast<std::size_t>(std::llround(duration_s * rate_hz));
}

int64_t periodNs(double rate_hz) { return static_cast<int64_t>(std::llround(1e9 / rate_hz)); }

void writePng(const fs::path& p, const cv::Mat& m) { writePngFile(p.string(), m, 1); }

// Label rows of one image and the share of its pixels on moving objects.
double labelRows(const cv::Mat& label, int64_t stamp, int cam, const World& world, std::string& rows) {
  struct Box {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    std::size_t pixels = 0;
  };
  const auto& objs = world.traffic.objects();
  std::vector<Box> boxes(objs.size() + 1);  // by id
  for (int v = 0; v < label.rows; ++v) {
    const uint16_t* row = label.ptr<uint16_t>(v);
    for (int u = 0; u < label.cols; ++u) {
      if (!row[u]) continue;
      Box& b = boxes[row[u]];
      b.x0 = std::min(b.x0, u), b.x1 = std::max(b.x1, u), b.y0 = std::min(b.y0, v), b.y1 = std::max(b.y1, v);
      ++b.pixels;
    }
  }
  std::size_t moving = 0;
  for (std::size_t id = 1; id < boxes.size(); ++id) {
    const Box& b = boxes[id];
    if (!b.pixels) continue;
    const TrafficObject& o = objs[id - 1];
    if (o.moving) moving += b.pixels;
    rows += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", stamp, cam, id, cocoName(o.cls), cocoId(o.cls),
                        o.moving ? 1 : 0, b.x0, b.y0, b.x1, b.y1, b.pixels);
  }
  return static_cast<double>(moving) / static_cast<double>(label.total());
}

}  // namespace

void writeScenarioFile(const World& world, const std::string& dir) {
  openOut(fs::path(dir) / "scenario.yaml") << formatScenario(world.scenario);
}

void writeCalibrationFile(const World& world, const std::string& dir) {
  fs::create_directories(dir);
  config::writeCalibration((fs::path(dir) / "calib.yaml").string(), world.calibration);
}

void writeImu(const World& world, const std::string& dir) {
  const auto samples = synthesizeImu(world.trajectory, world.frame, world.scenario.imu, world.seed, world.start,
                                     world.scenario.duration_s);
  std::ofstream out = openOut(fs::path(dir) / "imu0" / "data.csv");
  std::string text = "#timestamp [ns],w_x,w_y,w_z [rad/s],a_x,a_y,a_z [m/s^2]\n";
  for (const ImuSample& s : samples)
    text += fmt::format("{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f}\n", s.stamp_ns, s.gyro_b.x(), s.gyro_b.y(),
                        s.gyro_b.z(), s.accel_b.x(), s.accel_b.y(), s.accel_b.z());
  out << text;
}

void writeTruth(const World& world, const std::string& dir) {
  std::ofstream out = openOut(fs::path(dir) / "truth.csv");
  std::string text = std::string(kTruthCsvHeader) + "\n";
  const std::size_t n = sampleCount(world.scenario.duration_s, kTruthRate_hz);
  const int64_t period = periodNs(kTruthRate_hz);
  for (std::size_t k = 0; k < n; ++k) {
    const int64_t dt = static_cast<int64_t>(k) * period;
    const BodyState b = world.trajectory.at(static_cast<double>(dt) * 1e-9);
    SolutionEpoch e;
    e.time = GpsTime{world.start.ns + dt};
    e.pos = world.frame.toEcef(b.p_w_b);
    e.vel = world.frame.vecToEcef(b.v_w_b);
    e.has_velocity = true;
    Eigen::Quaterniond q(b.R_w_b);
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    e.q_enu_body = q;
    e.has_attitude = true;
    text += truthCsvRow(e) + "\n";
  }
  out << text;
}

CameraStats writeCameras(const World& world, const std::string& dir_s, const ProgressFn& progress, int threads) {
  const auto t_begin = std::chrono::steady_clock::now();
  const fs::path dir(dir_s);
  const CameraSpec& cam = world.scenario.camera;
  const std::size_t n = sampleCount(world.scenario.duration_s, cam.rate_hz);
  const int64_t period = periodNs(cam.rate_hz);
  for (const char* sub : {"cam0/data", "cam1/data"}) fs::create_directories(dir / sub);
  if (cam.labels) fs::create_directories(dir / "labels" / "cam0"), fs::create_directories(dir / "labels" / "cam1");

  const StereoRenderer renderer(world);
  std::vector<std::string> rows(n);
  std::vector<double> share(n, 0.0);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto frame = [&](std::size_t k, StereoRenderer::Workspace& ws, std::array<CameraImage, 2>& img) {
    const int64_t stamp = world.start.ns + static_cast<int64_t>(k) * period;
    renderer.render(static_cast<double>(static_cast<int64_t>(k) * period) * 1e-9, static_cast<int64_t>(k), img, ws);
    const std::string name = fmt::format("{}.png", stamp);
    for (int c = 0; c < 2; ++c) {
      const std::string cname = c == 0 ? "cam0" : "cam1";
      const CameraImage& im = img[static_cast<std::size_t>(c)];
      writePng(dir / cname / "data" / name, im.image);
      if (!cam.labels) continue;
      writePng(dir / "labels" / cname / name, im.label);
      const double s = labelRows(im.label, stamp, c, world, rows[k]);
      if (c == 0) share[k] = s;
    }
  };
  auto work = [&](bool reporter) {
    StereoRenderer::Workspace ws;
    std::array<CameraImage, 2> img;
    try {
      // Frames are handed out one by one; each frame's files depend only on its index.
      for (std::size_t k = next++; k < n; k = next++) {
        frame(k, ws, img);
        ++done;
        if (reporter && progress) progress("cameras", static_cast<double>(done) / static_cast<double>(n));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;  // the others stop after their current frame
    }
  };
  if (threads <= 0) threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  // The frames run in parallel already; OpenCV's own workers inside remap would only compete.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  cv::setNumThreads(cv_threads);
  if (error) std::rethrow_exception(error);

  for (const char* c : {"cam0", "cam1"}) {
    std::string text = "#timestamp [ns],filename\n";
    for (std::size_t k = 0; k < n; ++k) {
      const int64_t stamp = world.start.ns + static_cast<int64_t>(k) * period;
      text += fmt::format("{},{}.png\n", stamp, stamp);
    }
    openOut(dir / c / "data.csv") << text;
  }
  CameraStats st;
  st.frames = n;
  if (cam.labels) {
    std::string text = "#timestamp [ns],camera,object_id,class,coco_id,moving,x_min,y_min,x_max,y_max,pixels\n";
    for (const std::string& r : rows) text += r;
    openOut(dir / "labels" / "objects.csv") << text;
    std::string list = "#object_id,class,coco_id,moving,length_m,width_m,height_m\n";
    for (const TrafficObject& o : world.traffic.objects())
      list += fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f}\n", o.id, cocoName(o.cls), cocoId(o.cls), o.moving ? 1 : 0,
                          o.size.x(), o.size.y(), o.size.z());
    openOut(dir / "labels" / "object_list.csv") << list;
    if (n > 0) {
      std::vector<double> sorted = share;
      std::sort(sorted.begin(), sorted.end());
      for (double s : share) st.moving_share_mean += s / static_cast<double>(n);
      st.moving_share_p95 = sorted[std::min(n - 1, static_cast<std::size_t>(0.95 * static_cast<double>(n)))];
      st.moving_share_max = sorted.back();
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return st;
}

}  // namespace canyon::sim
