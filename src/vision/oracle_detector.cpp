#include "vision/oracle_detector.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "common/diagnostics.h"
#include "vision/coco_names.h"

namespace canyon::vision {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

struct Extent {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1, pixels = 0;
};

}  // namespace

ObjectTable readObjectList(const std::filesystem::path& dataset_dir) {
  const auto file = dataset_dir / "labels" / "object_list.csv";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open the object list of the labels");
  ObjectTable table;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto c = splitCsv(line);
    try {
      if (c.size() < 4) throw std::invalid_argument("columns");
      LabelledObject o;
      o.id = static_cast<uint32_t>(std::stoul(c[0]));
      o.class_name = canonicalClassName(c[1]);
      o.coco_id = std::stoi(c[2]);
      o.moving = std::stoi(c[3]) != 0;
      table[o.id] = std::move(o);
    } catch (const std::exception&) {
      throw InputError(file.string(), n, "expected object_id,class,coco_id,moving,...");
    }
  }
  return table;
}

cv::Mat readLabelImage(const std::filesystem::path& dataset_dir, int64_t stamp_ns, int camera) {
  const auto file = dataset_dir / "labels" / ("cam" + std::to_string(camera)) / (std::to_string(stamp_ns) + ".png");
  if (!std::filesystem::is_regular_file(file)) throw InputError(file.string(), 0, "missing label image");
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(file.string(), 0, "missing or undecodable label image");
  if (m.type() != CV_16UC1) throw InputError(file.string(), 0, "label image is not 16-bit single-channel");
  return m;
}

DetectionResult oracleDetections(const cv::Mat& label16, const ObjectTable& objects, const OracleOptions& options) {
  CV_Assert(label16.type() == CV_16UC1);
  std::vector<std::string> wanted;
  for (const auto& c : options.dynamic_classes) wanted.push_back(canonicalClassName(c));
  std::map<uint16_t, Extent> ext;  // by object id: deterministic order
  for (int v = 0; v < label16.rows; ++v) {
    const uint16_t* row = label16.ptr<uint16_t>(v);
    for (int u = 0; u < label16.cols; ++u) {
      if (row[u] == 0) continue;
      Extent& e = ext[row[u]];
      e.x0 = std::min(e.x0, u), e.x1 = std::max(e.x1, u);
      e.y0 = std::min(e.y0, v), e.y1 = std::max(e.y1, v);
      ++e.pixels;
    }
  }
  DetectionResult r;
  std::vector<uint16_t> ids;  // object id of each detection
  for (const auto& [id, e] : ext) {
    const auto it = objects.find(id);
    if (it == objects.end() || e.pixels < options.min_pixels) continue;
    const LabelledObject& o = it->second;
    if (options.moving_only && !o.moving) continue;
    if (std::find(wanted.begin(), wanted.end(), o.class_name) == wanted.end()) continue;
    Detection d;
    d.class_id = o.coco_id;
    d.class_name = o.class_name;
    d.score = 1.0f;
    d.box = cv::Rect2f(static_cast<float>(e.x0), static_cast<float>(e.y0), static_cast<float>(e.x1 - e.x0 + 1),
                       static_cast<float>(e.y1 - e.y0 + 1));
    d.dynamic_class = true;
    r.detections.push_back(std::move(d));
    ids.push_back(id);
  }
  r.mask = cv::Mat::zeros(label16.size(), CV_8U);
  auto value = [](std::size_t i) { return static_cast<uchar>(std::min<std::size_t>(i + 1, 254)); };
  if (options.shape == OracleShape::kPixels) {
    std::unordered_map<uint16_t, uchar> lut;
    for (std::size_t i = 0; i < ids.size(); ++i) lut[ids[i]] = value(i);
    for (int v = 0; v < label16.rows; ++v) {
      const uint16_t* in = label16.ptr<uint16_t>(v);
      uchar* out = r.mask.ptr<uchar>(v);
      for (int u = 0; u < label16.cols; ++u)
        if (in[u] != 0)
          if (const auto it = lut.find(in[u]); it != lut.end()) out[u] = it->second;
    }
    return r;
  }
  std::vector<std::size_t> order(ids.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.detections[a].box.area() > r.detections[b].box.area();
  });
  for (std::size_t i : order) r.mask(cv::Rect(r.detections[i].box)).setTo(value(i));
  return r;
}

OracleDetector::OracleDetector(std::filesystem::path dataset_dir, OracleOptions options)
    : dir_(std::move(dataset_dir)), options_(std::move(options)), objects_(readObjectList(dir_)) {}

DetectionResult OracleDetector::detectAt(int64_t stamp_ns, const cv::Mat& image) {
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat label = readLabelImage(dir_, stamp_ns, options_.camera);
  if (!image.empty() && image.size() != label.size())
    throw InputError((dir_ / "labels").string(), 0, "label image size differs from the camera image");
  DetectionResult r = oracleDetections(label, objects_, options_);
  r.stamp_ns = stamp_ns;
  r.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

DetectionResult OracleDetector::detect(const cv::Mat&) {
  throw std::logic_error("the oracle detector needs the frame's stamp: call detectAt()");
}

}  // namespace canyon::vision
