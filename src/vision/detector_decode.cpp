#include "vision/detector_decode.h"

#include <algorithm>
#include <cmath>

namespace canyon::vision {
namespace {

/// Best class of row r over columns [first, cols): its index relative to `first` and score.
std::pair<int, float> bestClass(const TensorView& t, int r, int first) {
  int best = 0;
  float score = t.at(r, first);
  for (int c = first + 1; c < t.cols; ++c) {
    const float s = t.at(r, c);
    if (s > score) {
      score = s;
      best = c - first;
    }
  }
  return {best, score};
}

cv::Rect2f centreBox(double cx, double cy, double w, double h) {
  return {static_cast<float>(cx - 0.5 * w), static_cast<float>(cy - 0.5 * h), static_cast<float>(w),
          static_cast<float>(h)};
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

/// Rows [cx, cy, w, h, (obj), classes...] in input pixels (scaled by sx, sy).
void decodeCentreRows(const TensorView& t, bool has_obj, double sx, double sy, float conf,
                      std::vector<Candidate>& out) {
  const int first = has_obj ? 5 : 4;
  if (t.cols <= first) return;
  for (int r = 0; r < t.rows; ++r) {
    const float obj = has_obj ? t.at(r, 4) : 1.0f;
    if (obj < conf) continue;  // obj x cls <= obj: cheap early reject
    auto [cls, s] = bestClass(t, r, first);
    s *= obj;
    if (s < conf) continue;
    out.push_back({cls, s, centreBox(t.at(r, 0) * sx, t.at(r, 1) * sy, t.at(r, 2) * sx, t.at(r, 3) * sy)});
  }
}

}  // namespace

TensorView TensorView::rowMajor(const float* data, int rows, int cols) {
  return {data, rows, cols, static_cast<std::size_t>(cols), 1};
}

TensorView TensorView::channelMajor(const float* data, int rows, int cols) {
  return {data, rows, cols, 1, static_cast<std::size_t>(rows)};
}

void decodeDarknet(const TensorView& t, cv::Size input, float conf, std::vector<Candidate>& out) {
  if (t.cols <= 5) return;
  for (int r = 0; r < t.rows; ++r) {
    const auto [cls, s] = bestClass(t, r, 5);
    if (s < conf) continue;
    const double w = input.width, h = input.height;
    out.push_back({cls, s, centreBox(t.at(r, 0) * w, t.at(r, 1) * h, t.at(r, 2) * w, t.at(r, 3) * h)});
  }
}

void decodeYoloV5(const TensorView& rows, float conf, std::vector<Candidate>& out) {
  decodeCentreRows(rows, true, 1.0, 1.0, conf, out);
}

void decodeYoloV8(const TensorView& rows, float conf, std::vector<Candidate>& out) {
  decodeCentreRows(rows, false, 1.0, 1.0, conf, out);
}

int yoloGridCells(cv::Size input) {
  int n = 0;
  for (int s : kYoloStrides) n += ((input.width + s - 1) / s) * ((input.height + s - 1) / s);
  return n;
}

void decodeYoloX(const TensorView& t, cv::Size input, float conf, std::vector<Candidate>& out) {
  if (t.cols <= 5) return;
  int r = 0;
  for (int s : kYoloStrides) {
    const int gw = (input.width + s - 1) / s;
    const int gh = (input.height + s - 1) / s;
    for (int gy = 0; gy < gh; ++gy) {
      for (int gx = 0; gx < gw; ++gx, ++r) {
        if (r >= t.rows) return;
        const float obj = t.at(r, 4);
        if (obj < conf) continue;
        auto [cls, score] = bestClass(t, r, 5);
        score *= obj;
        if (score < conf) continue;
        const double cx = (static_cast<double>(t.at(r, 0)) + gx) * s;
        const double cy = (static_cast<double>(t.at(r, 1)) + gy) * s;
        const double w = std::exp(static_cast<double>(t.at(r, 2))) * s;
        const double h = std::exp(static_cast<double>(t.at(r, 3))) * s;
        out.push_back({cls, score, centreBox(cx, cy, w, h)});
      }
    }
  }
}

void decodeFastestDet(const TensorView& t, int grid_w, int grid_h, cv::Size input, float conf,
                      std::vector<Candidate>& out) {
  if (t.cols <= 5) return;
  const int cells = std::min(t.rows, grid_w * grid_h);
  for (int r = 0; r < cells; ++r) {
    const float obj = t.at(r, 0);
    if (obj < conf) continue;
    auto [cls, score] = bestClass(t, r, 5);
    score *= obj;
    if (score < conf) continue;
    const int gx = r % grid_w;
    const int gy = r / grid_w;
    const double cx = (std::tanh(static_cast<double>(t.at(r, 1))) + gx) / grid_w * input.width;
    const double cy = (std::tanh(static_cast<double>(t.at(r, 2))) + gy) / grid_h * input.height;
    const double w = sigmoid(t.at(r, 3)) * input.width;
    const double h = sigmoid(t.at(r, 4)) * input.height;
    out.push_back({cls, score, centreBox(cx, cy, w, h)});
  }
}

void decodeNanoDet(const std::vector<NanoDetLevel>& levels, float conf, std::vector<Candidate>& out) {
  for (const NanoDetLevel& L : levels) {
    const int bins = L.reg.cols / 4;
    if (bins < 1 || L.grid_w < 1) continue;
    for (int r = 0; r < L.cls.rows && r < L.reg.rows; ++r) {
      const auto [cls, score] = bestClass(L.cls, r, 0);
      if (score < conf) continue;
      const double cx = (r % L.grid_w) * L.stride + 0.5 * (L.stride - 1);
      const double cy = (r / L.grid_w) * L.stride + 0.5 * (L.stride - 1);
      double dist[4];
      for (int side = 0; side < 4; ++side) {
        // Softmax over the bins (max subtracted for stability), then its expectation.
        double mx = L.reg.at(r, side * bins);
        for (int b = 1; b < bins; ++b) mx = std::max(mx, static_cast<double>(L.reg.at(r, side * bins + b)));
        double sum = 0.0, expect = 0.0;
        for (int b = 0; b < bins; ++b) {
          const double e = std::exp(L.reg.at(r, side * bins + b) - mx);
          sum += e;
          expect += e * b;
        }
        dist[side] = expect / sum * L.stride;
      }
      out.push_back({cls, score,
                     cv::Rect2f(static_cast<float>(cx - dist[0]), static_cast<float>(cy - dist[1]),
                                static_cast<float>(dist[0] + dist[2]), static_cast<float>(dist[1] + dist[3]))});
    }
  }
}

}  // namespace canyon::vision
