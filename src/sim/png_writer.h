#pragma once
// A small PNG encoder for the dataset images: 8-bit grey, 8-bit BGR (stored as RGB) and 16-bit
// grey (label masks). cv::imwrite tries every PNG row filter on every row, which costs more than
// rendering the image; here every row gets one fixed filter (Sub for pictures, Up for labels)
// and zlib compresses at level 1 (Huffman only for pictures, RLE for labels). The bytes depend
// only on the pixels (no time stamps, no optional chunks), and any PNG reader decodes them.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace canyon::sim {

/// PNG file bytes of CV_8UC1, CV_8UC3 (BGR) or CV_16UC1 images; throws std::invalid_argument
/// for other types.
std::vector<unsigned char> encodePng(const cv::Mat& image, int zlib_level = 1);

/// Writes encodePng(image) to path; throws InputError when the file cannot be written.
void writePngFile(const std::string& path, const cv::Mat& image, int zlib_level = 1);

}  // namespace canyon::sim
