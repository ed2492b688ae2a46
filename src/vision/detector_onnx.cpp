// ONNX box detectors (FastestDet, NanoDet-m, YOLOX-Nano, and YOLOv5/v8 exports). The family is
// recognised from the output shapes after one forward pass at load time, because the files
// carry no reliable metadata (tensor names are even swapped in one NanoDet export).
#include <string>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "vision/detector_backends.h"
#include "vision/detector_decode.h"
#include "vision/detector_onnx_layout.h"

namespace canyon::vision {
namespace {

class OnnxDetector final : public BoxDetector {
 public:
  OnnxDetector(Setup s, const DetectorOptions& o, OnnxLayoutInfo layout)
      : BoxDetector(std::move(s), o), layout_(std::move(layout)) {}

 protected:
  void decode(const std::vector<cv::Mat>& outputs, float conf, std::vector<Candidate>& out) const override {
    const cv::Size in = setup().input;
    if (layout_.layout == OnnxLayout::kNanoDet) {
      std::vector<NanoDetLevel> levels;
      for (const NanoDetPair& p : layout_.nanodet) {
        const auto cls = squeezedShape(outputs[p.cls_output]);
        const auto reg = squeezedShape(outputs[p.reg_output]);
        levels.push_back({TensorView::rowMajor(outputs[p.cls_output].ptr<float>(), cls[0], cls[1]),
                          TensorView::rowMajor(outputs[p.reg_output].ptr<float>(), reg[0], reg[1]),
                          p.stride, p.grid_w});
      }
      decodeNanoDet(levels, conf, out);
      return;
    }
    const cv::Mat& o = outputs[0];
    const auto s = squeezedShape(o);
    const float* data = o.ptr<float>();
    // Rows = boxes / cells, columns = values per box, whichever way the export stores them.
    const int values = layout_.channel_major ? s[0] : s[1];
    const int rows = static_cast<int>(o.total()) / values;
    const TensorView t = layout_.channel_major ? TensorView::channelMajor(data, rows, values)
                                               : TensorView::rowMajor(data, rows, values);
    switch (layout_.layout) {
      case OnnxLayout::kYoloV5: decodeYoloV5(t, conf, out); break;
      case OnnxLayout::kYoloV8: decodeYoloV8(t, conf, out); break;
      case OnnxLayout::kYoloX: decodeYoloX(t, in, conf, out); break;
      case OnnxLayout::kFastestDet: decodeFastestDet(t, layout_.grid_w, layout_.grid_h, in, conf, out); break;
      case OnnxLayout::kNanoDet: break;
    }
  }

 private:
  OnnxLayoutInfo layout_;
};

/// Preprocessing each family was trained with (models/SOURCES.md).
void configureFamily(OnnxLayout layout, const DetectorOptions& o, BoxDetector::Setup& s) {
  switch (layout) {
    case OnnxLayout::kYoloV5:
    case OnnxLayout::kYoloV8:  // Ultralytics: RGB /255, centred letterbox
      s.blob = {1.0 / 255.0, {}, {1.0, 1.0, 1.0}, true};
      chooseFit(o, true, s);
      break;
    case OnnxLayout::kYoloX:  // official YOLOX: BGR 0..255, letterbox at the top-left corner
      s.blob = {1.0, {}, {1.0, 1.0, 1.0}, false};
      chooseFit(o, true, s);
      s.placement = PadPlacement::kTopLeft;
      break;
    case OnnxLayout::kFastestDet:  // BGR /255, stretched
      s.blob = {1.0 / 255.0, {}, {1.0, 1.0, 1.0}, false};
      chooseFit(o, false, s);
      break;
    case OnnxLayout::kNanoDet:  // BGR, ImageNet mean/std in 0..255 units, stretched
      s.blob = {1.0, {103.53, 116.28, 123.675}, {57.375, 57.12, 58.395}, false};
      chooseFit(o, false, s);
      break;
  }
}

}  // namespace

std::unique_ptr<Detector> makeOnnxDetector(const DetectorOptions& options) {
  const std::filesystem::path file = options.model_path;
  requireModelFile(file, "ONNX model");
  BoxDetector::Setup s;
  if (options.input_width > 0) {
    s.input = {options.input_width, options.input_height};
  } else if (const auto size = onnxInputSize(file)) {
    s.input = *size;
  } else {
    throw InputError(file.string(), 0, "input size is not fixed in the model; set detector.input_width/height");
  }
  s.class_names = boxClassNames(options);
  s.net = loadNet(file, [&] { return cv::dnn::readNetFromONNX(file.string()); });

  std::vector<cv::Mat> outs;
  try {
    s.net.setInput(cv::Mat(std::vector<int>{1, 3, s.input.height, s.input.width}, CV_32F, cv::Scalar(0.0)));
    outs = forwardAll(s.net, s.net.getUnconnectedOutLayersNames());
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0,
                     fmt::format("ONNX model does not run at {}x{}: {}", s.input.width, s.input.height, e.err));
  }
  std::vector<std::vector<int>> shapes;
  std::string listed;
  for (const cv::Mat& o : outs) {
    if (o.type() != CV_32F || !o.isContinuous()) throw InputError(file.string(), 0, "output is not float32");
    shapes.push_back(squeezedShape(o));
    listed += fmt::format(" {}", shapeString(shapes.back()));
  }
  const auto layout = classifyOnnxOutputs(shapes, s.input, static_cast<int>(s.class_names.size()));
  if (!layout)
    throw InputError(file.string(), 0, fmt::format("outputs{} match no known detector layout for {} classes",
                                                   listed, s.class_names.size()));
  s.name = fmt::format("onnx-{}:{}", layoutName(layout->layout), file.stem().string());
  configureFamily(layout->layout, options, s);
  return std::make_unique<OnnxDetector>(std::move(s), options, *layout);
}

}  // namespace canyon::vision
