// Darknet YOLO (Yolo-Fastest 1.1 and 1.1-xl): OpenCV's darknet importer, input /255 RGB
// stretched to the [net] size of the .cfg; two YOLO outputs of (cells x anchors, 5 + classes).
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "vision/detector_backends.h"
#include "vision/detector_decode.h"

namespace canyon::vision {
namespace {

/// width= and height= of the [net] section (the first section of a darknet .cfg).
cv::Size cfgInputSize(const std::filesystem::path& cfg) {
  std::ifstream in(cfg);
  if (!in) throw InputError(cfg.string(), 0, "cannot open darknet cfg");
  std::string line;
  int width = 0, height = 0, section = 0;
  std::size_t lineno = 0, first_line = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line[0] == '[') {
      if (++section > 1) break;
      first_line = lineno;
      if (line.rfind("[net]", 0) != 0 && line.rfind("[network]", 0) != 0)
        throw InputError(cfg.string(), lineno, "darknet cfg must start with a [net] section");
      continue;
    }
    const auto eq = line.find('=');
    if (section != 1 || eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    try {
      if (key == "width") width = std::stoi(line.substr(eq + 1));
      if (key == "height") height = std::stoi(line.substr(eq + 1));
    } catch (const std::exception&) {
      throw InputError(cfg.string(), lineno, "unreadable " + key);
    }
  }
  if (section == 0) throw InputError(cfg.string(), 0, "not a darknet cfg (no [net] section)");
  if (width <= 0 || height <= 0)
    throw InputError(cfg.string(), first_line, "[net] section has no positive width and height");
  return {width, height};
}

class DarknetDetector final : public BoxDetector {
 public:
  using BoxDetector::BoxDetector;

 protected:
  void decode(const std::vector<cv::Mat>& outputs, float conf, std::vector<Candidate>& out) const override {
    for (const cv::Mat& o : outputs)
      decodeDarknet(TensorView::rowMajor(o.ptr<float>(), o.rows, o.cols), setup().input, conf, out);
  }
};

}  // namespace

std::unique_ptr<Detector> makeDarknetDetector(const DetectorOptions& options) {
  const std::filesystem::path cfg = options.model_path;
  std::filesystem::path weights = cfg;
  weights.replace_extension(".weights");
  requireModelFile(cfg, "darknet cfg");
  requireModelFile(weights, "darknet weights (expected beside the .cfg)");

  BoxDetector::Setup s;
  s.name = fmt::format("darknet:{}", cfg.stem().string());
  s.input = options.input_width > 0 ? cv::Size(options.input_width, options.input_height) : cfgInputSize(cfg);
  s.blob = {1.0 / 255.0, {}, {1.0, 1.0, 1.0}, true};
  chooseFit(options, false, s);
  s.class_names = boxClassNames(options);
  // The cfg alone first, so that a failure is blamed on the right one of the two files.
  loadNet(cfg, [&] { return cv::dnn::readNetFromDarknet(cfg.string()); });
  s.net = loadNet(weights, [&] { return cv::dnn::readNetFromDarknet(cfg.string(), weights.string()); });

  // One forward at load time: checks that the weights fit the cfg and the class count fits the
  // names (otherwise every label would be wrong), and moves OpenCV's first-call allocations out
  // of the first keyframe's latency budget.
  std::vector<cv::Mat> outs;
  try {
    s.net.setInput(cv::Mat(std::vector<int>{1, 3, s.input.height, s.input.width}, CV_32F, cv::Scalar(0.0)));
    outs = forwardAll(s.net, s.net.getUnconnectedOutLayersNames());
  } catch (const cv::Exception& e) {
    throw InputError(weights.string(), 0, "darknet model does not run (weights do not fit the cfg?): " + e.err);
  }
  for (const cv::Mat& o : outs)
    if (o.dims != 2 || o.type() != CV_32F || o.cols != 5 + static_cast<int>(s.class_names.size()))
      throw InputError(cfg.string(), 0, fmt::format("YOLO output {} does not have 5 + {} columns",
                                                    shapeString(squeezedShape(o)), s.class_names.size()));
  return std::make_unique<DarknetDetector>(std::move(s), options);
}

}  // namespace canyon::vision
