// ENet (Torch7, Cityscapes) semantic segmenter: the mask marks every pixel whose most likely
// class is dynamic (255: no instance), and each connected region of one dynamic class large
// enough is also reported as a Detection, so callers that count objects see something. Regions
// are not instances: people side by side merge into one "person" region. Images far from the
// 2:1 training shape are covered by tiles (segmenter_tiling.h), one forward pass each.
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "vision/coco_names.h"
#include "vision/detector_backends.h"
#include "vision/segmenter_tiling.h"

namespace canyon::vision {
namespace {

class EnetSegmenter final : public Detector {
 public:
  EnetSegmenter(cv::dnn::Net net, std::string name, cv::Size input, std::vector<std::string> names,
                std::vector<bool> dynamic, float min_area, double max_stretch)
      : net_(std::move(net)), name_(std::move(name)), input_(input), names_(std::move(names)),
        dynamic_(std::move(dynamic)), min_area_(min_area), max_stretch_(max_stretch) {}

  std::string name() const override { return name_; }

  DetectionResult detect(const cv::Mat& bgr_or_gray) override {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const cv::Mat bgr = toBgr(bgr_or_gray);
    const SegmenterTiling plan = planSegmenterTiles(bgr.size(), input_, max_stretch_);
    cv::Mat labels(plan.canvas, CV_8U, cv::Scalar(0)), prob(plan.canvas, CV_32F, cv::Scalar(0.0));
    DetectionResult r;
    for (std::size_t i = 0; i < plan.tiles.size(); ++i) {
      cv::Mat tile;
      cv::resize(bgr(plan.tiles[i]), tile, input_, 0.0, 0.0, cv::INTER_LINEAR);
      net_.setInput(makeBlob(tile, {1.0 / 255.0, {}, {1.0, 1.0, 1.0}, true}));
      const auto f0 = Clock::now();
      const cv::Mat scores = net_.forward();
      r.forward_ms += std::chrono::duration<double, std::milli>(Clock::now() - f0).count();
      cv::Mat tile_labels, tile_prob;
      argmax(scores, tile_labels, tile_prob);
      paste(plan, i, tile_labels, tile_prob, labels, prob);
    }
    cv::Mat dyn_small(labels.size(), CV_8U, cv::Scalar(0));
    const InputTransform to_canvas{plan.scale_x, plan.scale_y, 0, 0, plan.canvas};
    for (int k = 0; k < static_cast<int>(dynamic_.size()); ++k) {
      if (!dynamic_[static_cast<std::size_t>(k)]) continue;
      const cv::Mat of_class = labels == k;
      dyn_small.setTo(255, of_class);
      addRegions(of_class, prob, k, to_canvas, r);
    }
    cv::resize(dyn_small, r.mask, bgr.size(), 0.0, 0.0, cv::INTER_NEAREST);
    r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return r;
  }

 private:
  /// Per-pixel best class (CV_8U) and, for dynamic pixels only, its softmax probability.
  void argmax(const cv::Mat& scores, cv::Mat& labels, cv::Mat& prob) const {
    const int classes = scores.size[1], h = scores.size[2], w = scores.size[3];
    const std::size_t plane = static_cast<std::size_t>(h) * static_cast<std::size_t>(w);
    const float* s = scores.ptr<float>();
    labels.create(h, w, CV_8U);
    prob = cv::Mat::zeros(h, w, CV_32F);
    auto* lab = labels.ptr<unsigned char>();
    auto* pr = prob.ptr<float>();
    for (std::size_t i = 0; i < plane; ++i) {
      int best = 0;
      float top = s[i];
      for (int c = 1; c < classes; ++c) {
        const float v = s[static_cast<std::size_t>(c) * plane + i];
        if (v > top) {
          top = v;
          best = c;
        }
      }
      lab[i] = static_cast<unsigned char>(best);
      if (!dynamic_[static_cast<std::size_t>(best)]) continue;
      double sum = 0.0;
      for (int c = 0; c < classes; ++c) sum += std::exp(static_cast<double>(s[static_cast<std::size_t>(c) * plane + i] - top));
      pr[i] = static_cast<float>(1.0 / sum);
    }
  }

  /// Copies the part of tile i's label map that the plan gives to that tile onto the canvas.
  static void paste(const SegmenterTiling& plan, std::size_t i, const cv::Mat& tile_labels,
                    const cv::Mat& tile_prob, cv::Mat& labels, cv::Mat& prob) {
    if (plan.tiles.size() == 1) {
      tile_labels.copyTo(labels);
      tile_prob.copyTo(prob);
      return;
    }
    const cv::Rect& t = plan.tiles[i];
    const int origin = static_cast<int>(std::lround(plan.vertical ? t.y * plan.scale_y : t.x * plan.scale_x));
    const int along = plan.vertical ? tile_labels.rows : tile_labels.cols;
    const int b = std::max(plan.own_begin[i], origin), e = std::min(plan.own_end[i], origin + along);
    if (e <= b) return;
    const int across = std::min(plan.vertical ? labels.cols : labels.rows, plan.vertical ? tile_labels.cols : tile_labels.rows);
    const cv::Rect src = plan.vertical ? cv::Rect(0, b - origin, across, e - b) : cv::Rect(b - origin, 0, e - b, across);
    const cv::Rect dst = plan.vertical ? cv::Rect(0, b, across, e - b) : cv::Rect(b, 0, e - b, across);
    tile_labels(src).copyTo(labels(dst));
    tile_prob(src).copyTo(prob(dst));
  }

  void addRegions(const cv::Mat& of_class, const cv::Mat& prob, int k, const InputTransform& t,
                  DetectionResult& r) const {
    cv::Mat comp, stats, centroids;
    const int n = cv::connectedComponentsWithStats(of_class, comp, stats, centroids, 8, CV_32S);
    const double min_px = static_cast<double>(min_area_) * of_class.rows * of_class.cols;
    std::vector<double> prob_sum(static_cast<std::size_t>(n), 0.0);
    for (int y = 0; y < comp.rows; ++y) {
      const int* c = comp.ptr<int>(y);
      const float* p = prob.ptr<float>(y);
      for (int x = 0; x < comp.cols; ++x)
        if (c[x] > 0) prob_sum[static_cast<std::size_t>(c[x])] += p[x];
    }
    for (int i = 1; i < n; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (area < min_px) continue;
      Detection d;
      d.class_id = k;
      d.class_name = names_[static_cast<std::size_t>(k)];
      d.score = static_cast<float>(prob_sum[static_cast<std::size_t>(i)] / area);
      d.box = t.boxToImage(cv::Rect2f(static_cast<float>(stats.at<int>(i, cv::CC_STAT_LEFT)),
                                      static_cast<float>(stats.at<int>(i, cv::CC_STAT_TOP)),
                                      static_cast<float>(stats.at<int>(i, cv::CC_STAT_WIDTH)),
                                      static_cast<float>(stats.at<int>(i, cv::CC_STAT_HEIGHT))));
      d.dynamic_class = true;
      r.detections.push_back(std::move(d));
    }
  }

  cv::dnn::Net net_;
  std::string name_;
  cv::Size input_;
  std::vector<std::string> names_;
  std::vector<bool> dynamic_;
  float min_area_;
  double max_stretch_;
};

}  // namespace

std::unique_ptr<Detector> makeEnetSegmenter(const DetectorOptions& options) {
  const std::filesystem::path file = options.model_path;
  requireModelFile(file, "ENet Torch7 model");
  // The model only gives sensible labels at its training size (models/SOURCES.md).
  const cv::Size input = options.input_width > 0 ? cv::Size(options.input_width, options.input_height) : cv::Size(640, 320);
  std::vector<std::string> names =
      options.class_names_path.empty() ? cityscapesClassNames() : readClassNames(options.class_names_path);
  std::vector<bool> dynamic = classFlags(names, options.segmenter_dynamic_classes, "detector.segmenter_dynamic_classes");
  cv::dnn::Net net = loadNet(file, [&] { return cv::dnn::readNetFromTorch(file.string()); });
  cv::Mat out;
  try {  // one forward at load time: checks the class count, warms OpenCV up
    net.setInput(cv::Mat(std::vector<int>{1, 3, input.height, input.width}, CV_32F, cv::Scalar(0.0)));
    out = net.forward();
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0, "ENet model does not run: " + e.err);
  }
  if (out.dims != 4 || out.type() != CV_32F || out.size[1] != static_cast<int>(names.size()))
    throw InputError(file.string(), 0, fmt::format("segmenter output {} does not have {} class planes",
                                                   shapeString(squeezedShape(out)), names.size()));
  return std::make_unique<EnetSegmenter>(std::move(net), fmt::format("torch-enet:{}", file.stem().string()), input,
                                         std::move(names), std::move(dynamic), options.segmenter_min_area,
                                         options.segmenter_max_stretch);
}

}  // namespace canyon::vision
