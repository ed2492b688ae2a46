// Shared setup of the front-end (and tracker) tests: a seeded smooth random texture and the
// 320x240 pinhole camera (f 300 px) their synthetic scenes are rendered for.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/camera_model.h"

namespace canyon::vision::test {

// Blurred uniform noise stretched to 0..255: well-textured for corners and KLT, the same
// image for the same seed.
inline cv::Mat texture(cv::Size s, unsigned seed, int blur_px = 7, double blur_sigma = 2.0) {
  cv::Mat m(s, CV_8U);
  cv::theRNG().state = seed;
  cv::randu(m, 0, 255);
  cv::GaussianBlur(m, m, cv::Size(blur_px, blur_px), blur_sigma);
  cv::normalize(m, m, 0, 255, cv::NORM_MINMAX);
  return m;
}

inline const CameraModel kCam(320, 240, 300, 300, 160, 120, DistortionModel::kNone, {});

}  // namespace canyon::vision::test
