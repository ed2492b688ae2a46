#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "sim/png_writer.h"

using namespace canyon::sim;

namespace {

void expectRoundTrip(const cv::Mat& m) {
  const std::vector<unsigned char> bytes = encodePng(m);
  const cv::Mat back = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), m.type());
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  EXPECT_EQ(encodePng(m), bytes) << "deterministic";
}

}  // namespace

TEST(PngWriter, DecodesToTheSamePixels) {
  cv::RNG rng(3);
  cv::Mat grey(37, 53, CV_8UC1), bgr(20, 31, CV_8UC3), label(48, 64, CV_16UC1, cv::Scalar(0));
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  label(cv::Rect(10, 5, 20, 30)).setTo(513);
  label(cv::Rect(40, 20, 5, 5)).setTo(65535);
  expectRoundTrip(grey);
  expectRoundTrip(bgr);
  expectRoundTrip(label);
  expectRoundTrip(grey(cv::Rect(3, 4, 20, 10)));  // not continuous in memory
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_32F)), std::invalid_argument);
  const auto path = std::filesystem::temp_directory_path() / "canyon_png_writer.png";
  writePngFile(path.string(), bgr);
  EXPECT_EQ(cv::norm(cv::imread(path.string(), cv::IMREAD_UNCHANGED), bgr, cv::NORM_INF), 0.0);
  std::filesystem::remove(path);
}
