#include "vision/detector_onnx_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "vision/detector_decode.h"

namespace canyon::vision {

const char* layoutName(OnnxLayout layout) {
  switch (layout) {
    case OnnxLayout::kYoloV5: return "yolov5";
    case OnnxLayout::kYoloV8: return "yolov8";
    case OnnxLayout::kYoloX: return "yolox";
    case OnnxLayout::kFastestDet: return "fastestdet";
    case OnnxLayout::kNanoDet: return "nanodet";
  }
  return "?";
}

namespace {

std::optional<OnnxLayoutInfo> classifyNanoDet(const std::vector<std::vector<int>>& shapes,
                                              cv::Size input, int nc) {
  if (shapes.size() < 2 || shapes.size() % 2 != 0) return std::nullopt;
  // Cells -> (class output, regression output). The exporters list the tensors in different
  // orders (and misname them), so only the shapes are trusted.
  std::map<int, std::pair<int, int>> by_cells;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const auto& s = shapes[i];
    if (s.size() != 2) return std::nullopt;
    auto& slot = by_cells.try_emplace(s[0], -1, -1).first->second;
    int& which = s[1] == nc ? slot.first : slot.second;
    if (which != -1 || (s[1] != nc && (s[1] % 4 != 0 || s[1] < 4))) return std::nullopt;
    which = static_cast<int>(i);
  }
  OnnxLayoutInfo info;
  info.layout = OnnxLayout::kNanoDet;
  for (const auto& [cells, pair] : by_cells) {
    if (pair.first < 0 || pair.second < 0) return std::nullopt;
    const double stride = std::sqrt(static_cast<double>(input.area()) / cells);
    const int s = static_cast<int>(std::lround(stride));
    if (s < 1 || (input.width / s) * (input.height / s) != cells) return std::nullopt;
    info.nanodet.push_back({static_cast<std::size_t>(pair.first), static_cast<std::size_t>(pair.second), s,
                            input.width / s});
  }
  std::sort(info.nanodet.begin(), info.nanodet.end(),
            [](const NanoDetPair& a, const NanoDetPair& b) { return a.stride < b.stride; });
  return info;
}

}  // namespace

std::optional<OnnxLayoutInfo> classifyOnnxOutputs(const std::vector<std::vector<int>>& shapes,
                                                  cv::Size input, int nc) {
  if (shapes.size() != 1) return classifyNanoDet(shapes, input, nc);
  const auto& s = shapes[0];
  OnnxLayoutInfo info;
  if (s.size() == 3 && s[0] == 5 + nc) {  // FastestDet (1, 85, G, G)
    info.layout = OnnxLayout::kFastestDet;
    info.channel_major = true;
    info.grid_h = s[1];
    info.grid_w = s[2];
    return info;
  }
  if (s.size() != 2) return std::nullopt;
  const int rows = s[0], cols = s[1];
  const int cells = yoloGridCells(input);
  if (cols == 5 + nc) {
    // Same row width for three families; the row count tells them apart: FastestDet has one
    // stride-16 grid, YOLOX one row per cell of three grids, YOLOv5 three anchors per cell.
    const int gw = input.width / 16, gh = input.height / 16;
    if (rows == gw * gh) {
      info.layout = OnnxLayout::kFastestDet;
      info.grid_w = gw;
      info.grid_h = gh;
    } else if (rows == cells) {
      info.layout = OnnxLayout::kYoloX;
    } else {
      info.layout = OnnxLayout::kYoloV5;
    }
    return info;
  }
  if (rows == 4 + nc) {  // YOLOv8 (1, 84, N)
    info.layout = OnnxLayout::kYoloV8;
    info.channel_major = true;
    return info;
  }
  if (cols == 4 + nc) {  // a transposed YOLOv8 export
    info.layout = OnnxLayout::kYoloV8;
    return info;
  }
  return std::nullopt;
}

namespace {

/// The subset of the protobuf wire format needed to walk ONNX's ModelProto.
class ProtoReader {
 public:
  ProtoReader() = default;
  ProtoReader(const std::uint8_t* p, std::size_t n) : p_(p), end_(p + n) {}
  bool done() const { return p_ >= end_; }

  bool next(std::uint32_t& field, std::uint32_t& wire) {
    std::uint64_t key = 0;
    if (!varint(key)) return false;
    field = static_cast<std::uint32_t>(key >> 3);
    wire = static_cast<std::uint32_t>(key & 7u);
    return field != 0;
  }
  bool varint(std::uint64_t& v) {
    v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p_ >= end_) return false;
      const std::uint8_t b = *p_++;
      v |= static_cast<std::uint64_t>(b & 0x7fu) << shift;
      if (!(b & 0x80u)) return true;
    }
    return false;
  }
  bool message(ProtoReader& sub) {
    std::uint64_t n = 0;
    if (!varint(n) || n > static_cast<std::uint64_t>(end_ - p_)) return false;
    sub = ProtoReader(p_, static_cast<std::size_t>(n));
    p_ += n;
    return true;
  }
  bool string(std::string& s) {
    ProtoReader sub;
    if (!message(sub)) return false;
    s.assign(sub.p_, sub.end_);
    return true;
  }
  bool skip(std::uint32_t wire) {
    std::uint64_t v = 0;
    switch (wire) {
      case 0: return varint(v);
      case 1: return advance(8);
      case 2: return varint(v) && advance(v);
      case 5: return advance(4);
      default: return false;
    }
  }

 private:
  bool advance(std::uint64_t n) {
    if (n > static_cast<std::uint64_t>(end_ - p_)) return false;
    p_ += n;
    return true;
  }
  const std::uint8_t* p_ = nullptr;
  const std::uint8_t* end_ = nullptr;
};

struct ValueInfo {
  std::string name;
  std::vector<std::int64_t> dims;  // -1: symbolic
};

// Field numbers from onnx.proto: ModelProto.graph = 7; GraphProto.initializer = 5, input = 11;
// TensorProto.name = 8; ValueInfoProto.name = 1, type = 2; TypeProto.tensor_type = 1;
// TypeProto.Tensor.shape = 2; TensorShapeProto.dim = 1; Dimension.dim_value = 1.
bool parseDims(ProtoReader shape, std::vector<std::int64_t>& dims) {
  std::uint32_t f = 0, w = 0;
  while (!shape.done()) {
    if (!shape.next(f, w)) return false;
    if (f != 1 || w != 2) {
      if (!shape.skip(w)) return false;
      continue;
    }
    ProtoReader dim;
    if (!shape.message(dim)) return false;
    std::int64_t value = -1;
    while (!dim.done()) {
      std::uint32_t df = 0, dw = 0;
      if (!dim.next(df, dw)) return false;
      std::uint64_t v = 0;
      if (df == 1 && dw == 0) {
        if (!dim.varint(v)) return false;
        value = static_cast<std::int64_t>(v);
      } else if (!dim.skip(dw)) {
        return false;
      }
    }
    dims.push_back(value);
  }
  return true;
}

/// Descends through nested length-delimited fields, e.g. {2, 1, 2} = type.tensor_type.shape.
bool descend(ProtoReader r, std::initializer_list<std::uint32_t> path, ProtoReader& out) {
  for (std::uint32_t want : path) {
    bool found = false;
    while (!r.done() && !found) {
      std::uint32_t f = 0, w = 0;
      if (!r.next(f, w)) return false;
      if (f == want && w == 2) {
        ProtoReader sub;
        if (!r.message(sub)) return false;
        r = sub;
        found = true;
      } else if (!r.skip(w)) {
        return false;
      }
    }
    if (!found) return false;
  }
  out = r;
  return true;
}

bool parseValueInfo(ProtoReader r, ValueInfo& vi) {
  ProtoReader copy = r;
  std::uint32_t f = 0, w = 0;
  while (!copy.done()) {
    if (!copy.next(f, w)) return false;
    if (f == 1 && w == 2) {
      if (!copy.string(vi.name)) return false;
    } else if (!copy.skip(w)) {
      return false;
    }
  }
  ProtoReader shape;
  if (descend(r, {2, 1, 2}, shape)) return parseDims(shape, vi.dims);
  return true;  // no shape recorded: dims stay empty
}

}  // namespace

std::optional<cv::Size> onnxInputSize(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open model");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& why) { return InputError(file.string(), 0, "not a valid ONNX model: " + why); };

  ProtoReader model(bytes.data(), bytes.size()), graph;
  std::uint32_t f = 0, w = 0;
  bool have_graph = false;
  while (!model.done()) {
    if (!model.next(f, w)) throw bad("malformed protobuf");
    if (f == 7 && w == 2) {
      if (!model.message(graph)) throw bad("truncated graph");
      have_graph = true;
    } else if (!model.skip(w)) {
      throw bad("malformed protobuf");
    }
  }
  if (!have_graph) throw bad("no graph");

  std::set<std::string> initializers;
  std::vector<ValueInfo> inputs;
  while (!graph.done()) {
    if (!graph.next(f, w)) throw bad("malformed graph");
    ProtoReader sub;
    if (f == 5 && w == 2) {
      if (!graph.message(sub)) throw bad("truncated initializer");
      while (!sub.done()) {  // keep only the name (field 8) of the weight tensor
        std::uint32_t tf = 0, tw = 0;
        std::string name;
        if (!sub.next(tf, tw)) throw bad("malformed initializer");
        if (tf == 8 && tw == 2) {
          if (!sub.string(name)) throw bad("malformed initializer");
          initializers.insert(name);
        } else if (!sub.skip(tw)) {
          throw bad("malformed initializer");
        }
      }
    } else if (f == 11 && w == 2) {
      ValueInfo vi;
      if (!graph.message(sub) || !parseValueInfo(sub, vi)) throw bad("malformed graph input");
      inputs.push_back(std::move(vi));
    } else if (!graph.skip(w)) {
      throw bad("malformed graph");
    }
  }
  for (const ValueInfo& vi : inputs) {
    if (initializers.count(vi.name)) continue;  // old exporters list the weights as inputs too
    if (vi.dims.size() != 4) throw bad(fmt::format("first input '{}' is not an NCHW image", vi.name));
    if (vi.dims[2] <= 0 || vi.dims[3] <= 0) return std::nullopt;
    return cv::Size(static_cast<int>(vi.dims[3]), static_cast<int>(vi.dims[2]));
  }
  throw bad("graph has no input");
}

}  // namespace canyon::vision
