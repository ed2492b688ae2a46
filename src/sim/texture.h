#pragma once
// A mip-mapped texture for the rasteriser: levels halve in size down to 4 texels, addressing wraps
// (sizes are powers of two), samples are bilinear within the level whose texel footprint is
// closest to one pixel. An optional alpha channel cuts the texture out (alpha < 128: no surface).
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::sim {

class Texture {
 public:
  Texture() = default;
  /// base: CV_8UC1 or CV_8UC3 with power-of-two sides; alpha: empty or CV_8UC1 of the same size.
  explicit Texture(const cv::Mat& base, const cv::Mat& alpha = cv::Mat());

  int levels() const { return static_cast<int>(levels_.size()); }
  const cv::Mat& level(int l) const { return levels_[static_cast<std::size_t>(l)]; }
  const cv::Mat& alpha(int l) const { return alpha_[static_cast<std::size_t>(l)]; }
  bool hasAlpha() const { return !alpha_.empty(); }
  int width() const { return levels_.empty() ? 0 : levels_[0].cols; }
  int height() const { return levels_.empty() ? 0 : levels_[0].rows; }
  int channels() const { return levels_.empty() ? 1 : levels_[0].channels(); }

  /// As a grey texture (BGR converted), or unchanged if already grey.
  Texture toGray() const;

 private:
  std::vector<cv::Mat> levels_, alpha_;
};

/// Smallest power of two >= n.
int nextPow2(int n);

}  // namespace canyon::sim
