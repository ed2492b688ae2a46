#pragma once
// Image input of the front-end: the dataset folder layout of docs/cli.md
//   DIR/cam0/data.csv   "#timestamp [ns],filename" and DIR/cam0/data/<filename>
//   DIR/cam1/...        the right camera, same layout (optional: without it the source is mono)
// and video files through cv::VideoCapture (mono; stamps from the frame rate).
// Damage follows docs/cli.md: a source that cannot be used at all throws InputError naming the
// file; a single missing or undecodable frame is a warning in Diagnostics and is skipped (a
// missing right frame gives a left-only frame), so every intact frame is still delivered.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "common/diagnostics.h"

namespace canyon::vision {

struct StereoFrame {
  int64_t stamp_ns = 0;   ///< GPS time of the left exposure, ns
  std::size_t index = 0;  ///< position in the source's listing (gaps where frames were skipped)
  cv::Mat left;           ///< CV_8UC1
  cv::Mat right;          ///< CV_8UC1; empty for a mono source or a missing right frame
};

class ImageSource {
 public:
  virtual ~ImageSource() = default;
  /// The next usable frame, nullopt at the end. Throws InputError at the end if no frame at
  /// all could be read.
  virtual std::optional<StereoFrame> next() = 0;
  /// Frames listed (an upper bound on what next() delivers).
  virtual std::size_t size() const = 0;
  virtual bool stereo() const = 0;
};

/// One camera's listing in data.csv.
struct ImageEntry {
  int64_t stamp_ns = 0;
  std::filesystem::path file;
  std::size_t csv_line = 0;
};
/// Reads DIR/camN/data.csv; malformed or non-increasing lines are warnings. Throws InputError
/// when the file is missing, lists no frame, or more than half its lines are damaged.
std::vector<ImageEntry> readImageList(const std::filesystem::path& cam_dir, Diagnostics& diag);

class StereoFolderSource final : public ImageSource {
 public:
  /// pair_tolerance_ns: a cam1 frame pairs with the cam0 frame nearest in time within this.
  StereoFolderSource(const std::filesystem::path& dir, Diagnostics& diag,
                     int64_t pair_tolerance_ns = 1'000'000);
  std::optional<StereoFrame> next() override;
  std::size_t size() const override { return left_.size(); }
  bool stereo() const override { return !right_.empty(); }

 private:
  const ImageEntry* pairedRight(int64_t stamp_ns) const;
  cv::Mat readImage(const ImageEntry& e, const std::filesystem::path& csv);

  Diagnostics* diag_;
  std::filesystem::path left_csv_, right_csv_;
  std::vector<ImageEntry> left_, right_;
  int64_t tolerance_ns_;
  std::size_t pos_ = 0, delivered_ = 0;
  cv::Size size_;  // of the first frame; later frames must match
};

class VideoSource final : public ImageSource {
 public:
  /// start_ns: stamp of frame 0; fps <= 0 takes the container's rate (10 Hz if it has none).
  VideoSource(const std::filesystem::path& file, Diagnostics& diag, int64_t start_ns = 0,
              double fps = 0.0);
  std::optional<StereoFrame> next() override;
  std::size_t size() const override { return frame_count_; }
  bool stereo() const override { return false; }
  double fps() const { return fps_; }

 private:
  Diagnostics* diag_;
  std::string file_;
  cv::VideoCapture cap_;
  std::size_t frame_count_ = 0, pos_ = 0;
  int64_t start_ns_;
  double fps_;
  bool ended_ = false;
};

/// A directory opens as a StereoFolderSource, a file as a VideoSource.
std::unique_ptr<ImageSource> openImageSource(const std::filesystem::path& path, Diagnostics& diag);

}  // namespace canyon::vision
