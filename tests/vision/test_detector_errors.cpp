// Missing, empty and corrupt model files give an InputError naming the file, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "vision/detector.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

class DetectorErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("canyon_test_detector_errors_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  /// makeDetector must throw InputError whose file() is `expected_file` (default: the model).
  static void expectInputError(const std::filesystem::path& model, const std::filesystem::path& expected_file = {}) {
    DetectorOptions o;
    o.model_path = model.string();
    const std::string want = (expected_file.empty() ? model : expected_file).string();
    try {
      makeDetector(o);
      FAIL() << "no error for " << model;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), want) << e.what();
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }

  std::filesystem::path dir_;
};

// Random but fixed bytes that no loader can take for a model.
std::string garbage(std::size_t n) {
  std::string s(n, '\0');
  unsigned x = 12345;
  for (auto& c : s) {
    x = x * 1103515245u + 12345u;
    c = static_cast<char>(x >> 24);
  }
  return s;
}

}  // namespace

TEST_F(DetectorErrors, MissingFiles) {
  expectInputError(dir_ / "absent.onnx");
  expectInputError(dir_ / "absent.cfg");
  expectInputError(dir_ / "absent.net");
}

TEST_F(DetectorErrors, EmptyFiles) {
  expectInputError(write("empty.onnx", ""));
  expectInputError(write("empty.net", ""));
}

TEST_F(DetectorErrors, CorruptOnnx) {
  expectInputError(write("corrupt.onnx", garbage(4096)));
  expectInputError(write("text.onnx", "this is not a model\n"));
}

TEST_F(DetectorErrors, CorruptTorch) { expectInputError(write("corrupt.net", garbage(4096))); }

TEST_F(DetectorErrors, DarknetWeightsMissingOrCorrupt) {
  const auto cfg = write("tiny.cfg",
                         "[net]\nwidth=64\nheight=64\nchannels=3\n\n"
                         "[convolutional]\nfilters=8\nsize=3\nstride=1\npad=1\nactivation=leaky\n");
  expectInputError(cfg, dir_ / "tiny.weights");  // no weights beside the cfg
  write("tiny.weights", garbage(10));             // far too short for the layer
  expectInputError(cfg, dir_ / "tiny.weights");
  // A cfg that is not a cfg.
  const auto bad = write("bad.cfg", "hello\nworld\n");
  write("bad.weights", garbage(64));
  expectInputError(bad);
}

TEST_F(DetectorErrors, TruncatedRealModel) {
  const auto models = modelsRoot(CANYON_SOURCE_DIR);
  const auto src = models ? *models / "yolox-nano_coco/yolox_nano_416.onnx" : std::filesystem::path();
  if (!models || !std::filesystem::exists(src)) GTEST_SKIP() << "skipped: data not found";
  std::ifstream in(src, std::ios::binary);
  std::string head(200000, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  expectInputError(write("truncated.onnx", head));
}

TEST_F(DetectorErrors, BadOptionsAreUsageErrors) {
  DetectorOptions o;
  EXPECT_THROW(makeDetector(o), UsageError);  // no model path
  o.model_path = write("model.xyz", "x").string();
  EXPECT_THROW(makeDetector(o), UsageError);  // unknown extension
  o.model_path = (dir_ / "absent.onnx").string();
  o.nms_iou = 0.0f;
  EXPECT_THROW(makeDetector(o), UsageError);  // options are checked before the file
}
