#include "vision/detector_common.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"

namespace canyon::vision {

cv::Point2d InputTransform::toInput(cv::Point2d p) const {
  return {p.x * scale_x + pad_x, p.y * scale_y + pad_y};
}

cv::Point2d InputTransform::toImage(cv::Point2d p) const {
  return {(p.x - pad_x) / scale_x, (p.y - pad_y) / scale_y};
}

cv::Rect2f InputTransform::boxToImage(const cv::Rect2f& b) const {
  const cv::Point2d tl = toImage({b.x, b.y});
  return {static_cast<float>(tl.x), static_cast<float>(tl.y),
          static_cast<float>(b.width / scale_x), static_cast<float>(b.height / scale_y)};
}

InputTransform fitTransform(cv::Size image, cv::Size input, bool letterbox, PadPlacement placement) {
  InputTransform t;
  if (!letterbox) {
    t.resized = input;
  } else {
    const double r = std::min(static_cast<double>(input.width) / image.width,
                              static_cast<double>(input.height) / image.height);
    t.resized = {std::clamp(static_cast<int>(std::lround(image.width * r)), 1, input.width),
                 std::clamp(static_cast<int>(std::lround(image.height * r)), 1, input.height)};
    if (placement == PadPlacement::kCentre) {
      t.pad_x = (input.width - t.resized.width) / 2;
      t.pad_y = (input.height - t.resized.height) / 2;
    }
  }
  // Per-axis scales of the image actually produced, so rounding of the resized size does not
  // shift boxes.
  t.scale_x = static_cast<double>(t.resized.width) / image.width;
  t.scale_y = static_cast<double>(t.resized.height) / image.height;
  return t;
}

cv::Mat applyTransform(const cv::Mat& image, const InputTransform& t, cv::Size input,
                       const cv::Scalar& pad_value) {
  cv::Mat resized;
  if (image.size() == t.resized) resized = image;
  else cv::resize(image, resized, t.resized, 0.0, 0.0, cv::INTER_LINEAR);
  if (t.resized == input) return resized;
  cv::Mat out(input, image.type(), pad_value);
  resized.copyTo(out(cv::Rect(t.pad_x, t.pad_y, t.resized.width, t.resized.height)));
  return out;
}

cv::Mat makeBlob(const cv::Mat& input_bgr, const BlobSpec& spec) {
  const bool plain = spec.mean == cv::Scalar() && spec.stddev == cv::Scalar(1.0, 1.0, 1.0);
  if (plain) return cv::dnn::blobFromImage(input_bgr, spec.scale, cv::Size(), cv::Scalar(), spec.swap_rb, false);
  cv::Mat f;
  input_bgr.convertTo(f, CV_32F, spec.scale);
  cv::subtract(f, spec.mean, f);
  cv::divide(f, spec.stddev, f);
  return cv::dnn::blobFromImage(f, 1.0, cv::Size(), cv::Scalar(), spec.swap_rb, false);
}

cv::Mat toBgr(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("detector: empty image");
  if (image.depth() != CV_8U) throw std::invalid_argument("detector: image must be 8-bit");
  cv::Mat bgr;
  switch (image.channels()) {
    case 1: cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR); return bgr;
    case 3: return image;
    case 4: cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR); return bgr;
    default: throw std::invalid_argument("detector: image must have 1, 3 or 4 channels");
  }
}

float iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0.0f ? inter / uni : 0.0f;
}

std::vector<Candidate> nonMaxSuppression(std::vector<Candidate> c, float iou_threshold, int max_keep) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return c[a].score > c[b].score; });
  std::vector<bool> suppressed(c.size(), false);
  std::vector<Candidate> kept;
  for (std::size_t oi = 0; oi < order.size() && static_cast<int>(kept.size()) < max_keep; ++oi) {
    const std::size_t i = order[oi];
    if (suppressed[i]) continue;
    kept.push_back(c[i]);
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const std::size_t j = order[oj];
      if (!suppressed[j] && c[j].class_id == c[i].class_id && iou(c[i].box, c[j].box) > iou_threshold)
        suppressed[j] = true;
    }
  }
  return kept;
}

DetectionResult makeBoxResult(const std::vector<Candidate>& kept, cv::Size image,
                              const std::vector<std::string>& class_names,
                              const std::vector<bool>& dynamic) {
  DetectionResult r;
  const cv::Rect2f frame(0.0f, 0.0f, static_cast<float>(image.width), static_cast<float>(image.height));
  for (const Candidate& c : kept) {
    const cv::Rect2f box = c.box & frame;
    if (box.area() <= 0.0f) continue;
    Detection d;
    d.class_id = c.class_id;
    const auto k = static_cast<std::size_t>(c.class_id);
    d.class_name = k < class_names.size() ? class_names[k] : std::to_string(c.class_id);
    d.score = c.score;
    d.box = box;
    d.dynamic_class = k < dynamic.size() && dynamic[k];
    r.detections.push_back(std::move(d));
  }
  r.mask = cv::Mat::zeros(image, CV_8U);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < r.detections.size(); ++i)
    if (r.detections[i].dynamic_class) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.detections[a].box.area() > r.detections[b].box.area();
  });
  for (std::size_t i : order) {
    const cv::Rect2f& b = r.detections[i].box;
    const cv::Point tl(static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y)));
    const cv::Point br(static_cast<int>(std::ceil(b.x + b.width)), static_cast<int>(std::ceil(b.y + b.height)));
    const cv::Rect px = cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), image);
    r.mask(px).setTo(static_cast<double>(std::min<std::size_t>(i + 1, 254)));
  }
  return r;
}

void requireModelFile(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string(), 0, what + " not found");
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string(), 0, what + " is not a regular file");
  if (std::filesystem::file_size(file, ec) == 0 || ec) throw InputError(file.string(), 0, what + " is empty");
}

cv::dnn::Net loadNet(const std::filesystem::path& file, const std::function<cv::dnn::Net()>& loader) {
  cv::dnn::Net net;
  try {
    net = loader();
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0, "cannot load model (corrupt or unsupported): " + e.err);
  }
  if (net.empty()) throw InputError(file.string(), 0, "cannot load model: OpenCV returned an empty network");
  return net;
}

std::vector<cv::Mat> forwardAll(cv::dnn::Net& net, const std::vector<std::string>& names) {
  std::vector<cv::Mat> outs;
  net.forward(outs, names);
  return outs;
}

std::vector<int> squeezedShape(const cv::Mat& m) {
  std::vector<int> s(m.size.p, m.size.p + m.dims);
  while (s.size() > 1 && s.front() == 1) s.erase(s.begin());
  return s;
}

std::string shapeString(const std::vector<int>& shape) {
  return fmt::format("({})", fmt::join(shape, ","));
}

}  // namespace canyon::vision
