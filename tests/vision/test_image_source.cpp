#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "common/data_paths.h"
#include "vision/image_source.h"

using namespace canyon;
using namespace canyon::vision;
namespace fs = std::filesystem;

namespace {

class TempDataset {
 public:
  TempDataset() {
    dir_ = fs::temp_directory_path() /
           ("canyon_imgsrc_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "cam0/data");
    fs::create_directories(dir_ / "cam1/data");
  }
  ~TempDataset() { fs::remove_all(dir_); }
  void image(const std::string& cam, int64_t stamp, int value) {
    cv::Mat m(48, 64, CV_8U, cv::Scalar(value));
    cv::imwrite((dir_ / cam / "data" / (std::to_string(stamp) + ".png")).string(), m);
  }
  void csv(const std::string& cam, const std::string& text) {
    std::ofstream(dir_ / cam / "data.csv") << "#timestamp [ns],filename\n" << text;
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

std::string listing(std::initializer_list<int64_t> stamps) {
  std::string s;
  for (int64_t t : stamps) s += std::to_string(t) + "," + std::to_string(t) + ".png\n";
  return s;
}

}  // namespace

TEST(ImageSource, ReadsAStereoFolder) {
  TempDataset d;
  for (int64_t t : {100, 200, 300}) {
    d.image("cam0", t, static_cast<int>(t / 10));
    d.image("cam1", t, static_cast<int>(t / 10) + 1);
  }
  d.csv("cam0", listing({100, 200, 300}));
  d.csv("cam1", listing({100, 200, 300}));
  Diagnostics diag;
  StereoFolderSource src(d.dir(), diag);
  EXPECT_TRUE(src.stereo());
  EXPECT_EQ(src.size(), 3u);
  int n = 0;
  while (auto f = src.next()) {
    EXPECT_EQ(f->stamp_ns, 100 * (n + 1));
    EXPECT_EQ(f->left.type(), CV_8UC1);
    EXPECT_EQ(f->left.at<uchar>(0, 0), 10 * (n + 1));
    EXPECT_EQ(f->right.at<uchar>(0, 0), 10 * (n + 1) + 1);
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(diag.count(), 0u);
}

TEST(ImageSource, ToleratesMissingAndCorruptFrames) {
  TempDataset d;
  constexpr int64_t k = 100'000'000;  // 10 Hz, ns
  for (int64_t t : {1 * k, 3 * k, 4 * k}) d.image("cam0", t, 50);
  std::ofstream(d.dir() / ("cam0/data/" + std::to_string(5 * k) + ".png")) << "not a png";
  for (int64_t t : {1 * k, 3 * k, 5 * k}) d.image("cam1", t, 60);  // no right frame at 4k
  d.csv("cam0", listing({1 * k, 2 * k, 3 * k, 4 * k, 5 * k}) + "garbage line\n");
  d.csv("cam1", listing({1 * k, 3 * k, 5 * k}));
  Diagnostics diag;
  StereoFolderSource src(d.dir(), diag);
  std::vector<int64_t> stamps;
  std::vector<bool> has_right;
  while (auto f = src.next()) {
    stamps.push_back(f->stamp_ns);
    has_right.push_back(!f->right.empty());
  }
  EXPECT_EQ(stamps, (std::vector<int64_t>{1 * k, 3 * k, 4 * k}));
  EXPECT_EQ(has_right, (std::vector<bool>{true, true, false}));
  std::string all;
  for (const Warning& w : diag.warnings()) all += w.toString() + "\n";
  ASSERT_EQ(diag.count(), 4u) << all;  // malformed line, missing 2k, cam1 gap at 4k, corrupt 5k
  EXPECT_NE(all.find("data.csv:7"), std::string::npos) << all;
  EXPECT_NE(all.find(std::to_string(2 * k) + ".png: missing image"), std::string::npos) << all;
  EXPECT_NE(all.find("no cam1 frame for timestamp " + std::to_string(4 * k)), std::string::npos) << all;
  EXPECT_NE(all.find(std::to_string(5 * k) + ".png: cannot decode"), std::string::npos) << all;
}

TEST(ImageSource, UnusableInputThrowsNamingTheFile) {
  TempDataset d;
  try {
    StereoFolderSource src(d.dir(), *std::make_unique<Diagnostics>());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam0/data.csv"), std::string::npos);
  }
  d.csv("cam0", "x,y\nz\n");
  Diagnostics diag;
  EXPECT_THROW(StereoFolderSource(d.dir(), diag), InputError);  // nothing usable listed
  d.csv("cam0", listing({100}));
  d.csv("cam1", listing({100}));
  Diagnostics diag2;
  StereoFolderSource src(d.dir(), diag2);  // listed, but the file is missing
  EXPECT_THROW(src.next(), InputError);
  Diagnostics strict(true);
  d.image("cam0", 100, 1);
  d.csv("cam0", listing({100, 200}));
  StereoFolderSource s2(d.dir(), strict);
  EXPECT_THROW({ while (s2.next()) {} }, InputError);  // --strict: the missing frame is fatal
}

TEST(ImageSource, VideoFile) {
  Diagnostics diag;
  EXPECT_THROW(VideoSource("/nonexistent/video.avi", diag), InputError);
  const fs::path junk = fs::temp_directory_path() / "canyon_junk_video.avi";
  std::ofstream(junk) << "this is not a video";
  try {
    VideoSource v(junk, diag);
    EXPECT_THROW(v.next(), InputError);  // a backend that opens it still decodes nothing
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("canyon_junk_video.avi"), std::string::npos);
  }
  fs::remove(junk);
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  auto src = openImageSource(*root / "camera/opencv_samples/vtest.avi", diag);
  EXPECT_FALSE(src->stereo());
  EXPECT_EQ(src->size(), 795u);
  const auto f0 = src->next(), f1 = src->next();
  ASSERT_TRUE(f0 && f1);
  EXPECT_EQ(f0->left.type(), CV_8UC1);
  EXPECT_EQ(f0->left.size(), cv::Size(768, 576));
  EXPECT_EQ(f1->stamp_ns - f0->stamp_ns, 100'000'000);
}
