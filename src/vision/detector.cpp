#include "vision/detector.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <opencv2/core/utility.hpp>

#include "common/diagnostics.h"
#include "vision/detector_backends.h"

namespace canyon::vision {

std::unique_ptr<Detector> makeDetector(const DetectorOptions& options) {
  options.validate();
  if (options.threads > 0) cv::setNumThreads(options.threads);
  std::string ext = std::filesystem::path(options.model_path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".cfg") return makeDarknetDetector(options);
  if (ext == ".onnx") return makeOnnxDetector(options);
  if (ext == ".net" || ext == ".t7") return makeEnetSegmenter(options);
  throw UsageError("detector.model_path: '" + options.model_path +
                   "' has an unknown model type (expected .cfg, .onnx or .net)");
}

}  // namespace canyon::vision
