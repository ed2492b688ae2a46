#include "vision/image_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace canyon::vision {
namespace fs = std::filesystem;
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

cv::Mat toGrey(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

std::vector<ImageEntry> readImageList(const fs::path& cam_dir, Diagnostics& diag) {
  const fs::path csv = cam_dir / "data.csv";
  std::ifstream in(csv);
  if (!in) throw InputError(csv.string(), 0, "cannot open image list");
  std::vector<ImageEntry> out;
  std::string line;
  std::size_t line_no = 0, bad = 0, total = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    ++total;
    const auto comma = t.find(',');
    ImageEntry e;
    e.csv_line = line_no;
    std::size_t used = 0;
    bool ok = comma != std::string::npos;
    if (ok) {
      try {
        e.stamp_ns = std::stoll(t.substr(0, comma), &used);
        ok = used == trim(t.substr(0, comma)).size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    const std::string name = ok ? trim(t.substr(comma + 1)) : std::string();
    if (!ok || name.empty()) {
      ++bad;
      diag.warn(csv.string(), line_no, "expected 'timestamp [ns],filename'");
      continue;
    }
    if (!out.empty() && e.stamp_ns <= out.back().stamp_ns) {
      ++bad;
      diag.warn(csv.string(), line_no, fmt::format("timestamp {} not after {}; line skipped", e.stamp_ns,
                                                   out.back().stamp_ns));
      continue;
    }
    e.file = cam_dir / "data" / name;
    out.push_back(std::move(e));
  }
  if (out.empty()) throw InputError(csv.string(), 0, "lists no image");
  if (2 * bad > total) {
    throw InputError(csv.string(), 0, fmt::format("{} of {} lines damaged", bad, total));
  }
  return out;
}

StereoFolderSource::StereoFolderSource(const fs::path& dir, Diagnostics& diag, int64_t pair_tolerance_ns)
    : diag_(&diag), tolerance_ns_(pair_tolerance_ns) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), 0, "not a directory");
  left_csv_ = dir / "cam0" / "data.csv";
  left_ = readImageList(dir / "cam0", diag);
  if (fs::exists(dir / "cam1", ec)) {
    right_csv_ = dir / "cam1" / "data.csv";
    right_ = readImageList(dir / "cam1", diag);
  }
}

const ImageEntry* StereoFolderSource::pairedRight(int64_t stamp_ns) const {
  auto it = std::lower_bound(right_.begin(), right_.end(), stamp_ns,
                             [](const ImageEntry& e, int64_t t) { return e.stamp_ns < t; });
  const ImageEntry* best = nullptr;
  int64_t best_dt = std::numeric_limits<int64_t>::max();
  for (auto c : {it, it == right_.begin() ? it : it - 1}) {
    if (c == right_.end()) continue;
    const int64_t dt = std::abs(c->stamp_ns - stamp_ns);
    if (dt < best_dt) best_dt = dt, best = &*c;
  }
  return best && best_dt <= tolerance_ns_ ? best : nullptr;
}

cv::Mat StereoFolderSource::readImage(const ImageEntry& e, const fs::path& csv) {
  std::error_code ec;
  if (!fs::is_regular_file(e.file, ec)) {
    diag_->warn(e.file.string(), 0, fmt::format("missing image listed at {}:{}; frame skipped", csv.string(), e.csv_line));
    return {};
  }
  cv::Mat m = cv::imread(e.file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) {
    diag_->warn(e.file.string(), 0, "cannot decode image (corrupt or not an image); frame skipped");
    return {};
  }
  if (m.depth() != CV_8U) {  // 16-bit PNGs: keep the upper 8 bits' range
    cv::Mat m8;
    m.convertTo(m8, CV_8U, 1.0 / 256.0);
    m = m8;
  }
  m = toGrey(m);
  if (size_.empty()) size_ = m.size();
  if (m.size() != size_) {
    diag_->warn(e.file.string(), 0, fmt::format("image is {}x{}, earlier frames {}x{}; frame skipped", m.cols,
                                                m.rows, size_.width, size_.height));
    return {};
  }
  return m;
}

std::optional<StereoFrame> StereoFolderSource::next() {
  while (pos_ < left_.size()) {
    const ImageEntry& e = left_[pos_];
    StereoFrame f;
    f.index = pos_++;
    f.stamp_ns = e.stamp_ns;
    f.left = readImage(e, left_csv_);
    if (f.left.empty()) continue;
    if (!right_.empty()) {
      if (const ImageEntry* r = pairedRight(e.stamp_ns)) {
        f.right = readImage(*r, right_csv_);
      } else {
        diag_->warn(right_csv_.string(), 0, fmt::format("no cam1 frame for timestamp {}; left image only", e.stamp_ns));
      }
    }
    ++delivered_;
    return f;
  }
  if (delivered_ == 0) throw InputError(left_csv_.string(), 0, "no listed image could be read");
  return std::nullopt;
}

VideoSource::VideoSource(const fs::path& file, Diagnostics& diag, int64_t start_ns, double fps)
    : diag_(&diag), file_(file.string()), start_ns_(start_ns), fps_(fps) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file_, 0, "no such video file");
  if (!cap_.open(file_) || !cap_.isOpened()) {
    throw InputError(file_, 0, "cannot open video (corrupt or unsupported format)");
  }
  const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
  frame_count_ = n > 0 && std::isfinite(n) ? static_cast<std::size_t>(n) : 0;
  if (fps_ <= 0.0) {
    fps_ = cap_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0.0) || !std::isfinite(fps_)) fps_ = 10.0;
  }
}

std::optional<StereoFrame> VideoSource::next() {
  if (ended_) return std::nullopt;
  cv::Mat m;
  if (!cap_.read(m) || m.empty()) {
    ended_ = true;
    if (pos_ == 0) throw InputError(file_, 0, "no frame could be decoded");
    // The container's count is a hint; a shortfall of more than a frame means damage.
    if (frame_count_ > pos_ + 1) {
      diag_->warn(file_, 0, fmt::format("video ends at frame {} of {} (truncated or corrupt)", pos_, frame_count_));
    }
    return std::nullopt;
  }
  StereoFrame f;
  f.index = pos_;
  f.stamp_ns = start_ns_ + static_cast<int64_t>(std::llround(static_cast<double>(pos_) * 1e9 / fps_));
  f.left = toGrey(m);
  ++pos_;
  return f;
}

std::unique_ptr<ImageSource> openImageSource(const fs::path& path, Diagnostics& diag) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return std::make_unique<StereoFolderSource>(path, diag);
  return std::make_unique<VideoSource>(path, diag);
}

}  // namespace canyon::vision
