#include "sim/texture.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace canyon::sim {
namespace {

bool pow2(int n) { return n > 0 && (n & (n - 1)) == 0; }

std::vector<cv::Mat> pyramid(const cv::Mat& base) {
  std::vector<cv::Mat> out{base};
  while (out.back().cols >= 8 && out.back().rows >= 8) {
    cv::Mat half;
    cv::resize(out.back(), half, cv::Size(out.back().cols / 2, out.back().rows / 2), 0, 0, cv::INTER_AREA);
    out.push_back(half);
  }
  return out;
}

}  // namespace

int nextPow2(int n) {
  int p = 1;
  while (p < n) p <<= 1;
  return p;
}

Texture::Texture(const cv::Mat& base, const cv::Mat& alpha) {
  if (!pow2(base.cols) || !pow2(base.rows) || base.depth() != CV_8U || (base.channels() != 1 && base.channels() != 3))
    throw std::invalid_argument("texture: needs an 8-bit 1- or 3-channel image with power-of-two sides");
  levels_ = pyramid(base.clone());
  if (!alpha.empty()) {
    if (alpha.size() != base.size() || alpha.type() != CV_8UC1)
      throw std::invalid_argument("texture: alpha must be 8-bit, of the image's size");
    alpha_ = pyramid(alpha.clone());
  }
}

Texture Texture::toGray() const {
  if (channels() == 1) return *this;
  Texture t;
  for (const cv::Mat& l : levels_) {
    cv::Mat g;
    cv::cvtColor(l, g, cv::COLOR_BGR2GRAY);
    t.levels_.push_back(g);
  }
  t.alpha_ = alpha_;
  return t;
}

}  // namespace canyon::sim
