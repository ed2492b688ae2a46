// Decoders and output-layout recognition on synthetic tensors with known boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/diagnostics.h"
#include "vision/detector_decode.h"
#include "vision/detector_onnx_layout.h"

using namespace canyon;
using namespace canyon::vision;

namespace {
constexpr int kNc = 80;
double logit(double p) { return std::log(p / (1.0 - p)); }
}  // namespace

TEST(DetectorDecode, YoloXGridDecode) {
  const cv::Size in(416, 416);
  const int rows = yoloGridCells(in);
  ASSERT_EQ(rows, 3549);
  std::vector<float> t(static_cast<std::size_t>(rows) * (5 + kNc), 0.0f);
  // Stride-16 grid starts after the 52x52 stride-8 cells; cell (gx=3, gy=2) of the 26x26 grid.
  const int r = 52 * 52 + 2 * 26 + 3;
  float* row = &t[static_cast<std::size_t>(r) * (5 + kNc)];
  row[0] = 0.5f;                              // dx
  row[1] = 0.25f;                             // dy
  row[2] = static_cast<float>(std::log(4.0));  // w = 4 * 16
  row[3] = static_cast<float>(std::log(2.0));  // h = 2 * 16
  row[4] = 0.9f;                              // objectness
  row[5 + 5] = 0.8f;                          // class 5 (bus)
  std::vector<Candidate> out;
  decodeYoloX(TensorView::rowMajor(t.data(), rows, 5 + kNc), in, 0.5f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].class_id, 5);
  EXPECT_NEAR(out[0].score, 0.72f, 1e-6);
  EXPECT_NEAR(out[0].box.x + out[0].box.width / 2, (3 + 0.5) * 16, 1e-3);
  EXPECT_NEAR(out[0].box.y + out[0].box.height / 2, (2 + 0.25) * 16, 1e-3);
  EXPECT_NEAR(out[0].box.width, 64.0, 1e-3);
  EXPECT_NEAR(out[0].box.height, 32.0, 1e-3);
  out.clear();
  decodeYoloX(TensorView::rowMajor(t.data(), rows, 5 + kNc), in, 0.75f, out);  // 0.72 < 0.75
  EXPECT_TRUE(out.empty());
}

TEST(DetectorDecode, FastestDetBothStorageOrders) {
  const int g = 22, cols = 5 + kNc, cells = g * g;
  const int gx = 7, gy = 11, cell = gy * g + gx;
  std::vector<float> rm(static_cast<std::size_t>(cells * cols), 0.0f), cm(rm.size(), 0.0f);
  const float v[6] = {0.9f, static_cast<float>(std::atanh(0.5)), 0.0f, static_cast<float>(logit(0.25)),
                      static_cast<float>(logit(0.5)), 0.7f};
  for (int c = 0; c < 5; ++c) {
    rm[static_cast<std::size_t>(cell * cols + c)] = v[c];
    cm[static_cast<std::size_t>(c * cells + cell)] = v[c];
  }
  rm[static_cast<std::size_t>(cell * cols + 5 + 2)] = v[5];  // class 2: car
  cm[static_cast<std::size_t>((5 + 2) * cells + cell)] = v[5];
  for (const TensorView& t : {TensorView::rowMajor(rm.data(), cells, cols), TensorView::channelMajor(cm.data(), cells, cols)}) {
    std::vector<Candidate> out;
    decodeFastestDet(t, g, g, {352, 352}, 0.3f, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].class_id, 2);
    EXPECT_NEAR(out[0].score, 0.63f, 1e-5);
    EXPECT_NEAR(out[0].box.x + out[0].box.width / 2, (7.5 / 22) * 352, 1e-3);
    EXPECT_NEAR(out[0].box.y + out[0].box.height / 2, (11.0 / 22) * 352, 1e-3);
    EXPECT_NEAR(out[0].box.width, 0.25 * 352, 1e-3);
    EXPECT_NEAR(out[0].box.height, 0.5 * 352, 1e-3);
  }
}

TEST(DetectorDecode, NanoDetDistributionExpectation) {
  // One stride-16 level of a 64x64 input (4x4 cells); cell (1, 2) has a class-0 score of 0.6.
  const int cells = 16, bins = 8;
  std::vector<float> cls(static_cast<std::size_t>(cells * kNc), 0.0f), reg(static_cast<std::size_t>(cells * 4 * bins), -20.0f);
  const int cell = 2 * 4 + 1;
  cls[static_cast<std::size_t>(cell * kNc)] = 0.6f;
  const int peak[4] = {1, 2, 3, 4};  // left, top, right, bottom: one-hot bins -> distances x16
  for (int s = 0; s < 4; ++s) reg[static_cast<std::size_t>(cell * 4 * bins + s * bins + peak[s])] = 20.0f;
  std::vector<Candidate> out;
  decodeNanoDet({{TensorView::rowMajor(cls.data(), cells, kNc), TensorView::rowMajor(reg.data(), cells, 4 * bins), 16, 4}},
                0.5f, out);
  ASSERT_EQ(out.size(), 1u);
  const double cx = 1 * 16 + 7.5, cy = 2 * 16 + 7.5;
  EXPECT_NEAR(out[0].box.x, cx - 16, 1e-3);
  EXPECT_NEAR(out[0].box.y, cy - 32, 1e-3);
  EXPECT_NEAR(out[0].box.x + out[0].box.width, cx + 48, 1e-3);
  EXPECT_NEAR(out[0].box.y + out[0].box.height, cy + 64, 1e-3);
}

TEST(DetectorDecode, YoloV5AndV8Rows) {
  const int cols5 = 5 + kNc;
  std::vector<float> v5(static_cast<std::size_t>(2 * cols5), 0.0f);
  const float a[5] = {100, 50, 40, 20, 0.8f};
  for (int c = 0; c < 5; ++c) v5[static_cast<std::size_t>(c)] = a[c];
  v5[5 + 7] = 0.5f;  // truck, score 0.4
  std::vector<Candidate> out;
  decodeYoloV5(TensorView::rowMajor(v5.data(), 2, cols5), 0.3f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].class_id, 7);
  EXPECT_NEAR(out[0].box.x, 80, 1e-4);
  // YOLOv8 is channel-major (84, N) without objectness.
  const int n = 3, cols8 = 4 + kNc;
  std::vector<float> v8(static_cast<std::size_t>(n * cols8), 0.0f);
  const int box = 2;
  const float b[4] = {200, 100, 20, 40};
  for (int c = 0; c < 4; ++c) v8[static_cast<std::size_t>(c * n + box)] = b[c];
  v8[static_cast<std::size_t>((4 + 1) * n + box)] = 0.9f;  // bicycle
  out.clear();
  decodeYoloV8(TensorView::channelMajor(v8.data(), n, cols8), 0.3f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].class_id, 1);
  EXPECT_NEAR(out[0].box.y, 80, 1e-4);
}

TEST(DetectorLayout, RecognisesTheStagedModelsFromShapes) {
  const auto fd512 = classifyOnnxOutputs({{1024, 85}}, {512, 512}, kNc);
  ASSERT_TRUE(fd512);
  EXPECT_EQ(fd512->layout, OnnxLayout::kFastestDet);
  EXPECT_EQ(fd512->grid_w, 32);
  const auto fd352 = classifyOnnxOutputs({{85, 22, 22}}, {352, 352}, kNc);
  ASSERT_TRUE(fd352);
  EXPECT_EQ(fd352->layout, OnnxLayout::kFastestDet);
  EXPECT_TRUE(fd352->channel_major);
  const auto yx = classifyOnnxOutputs({{3549, 85}}, {416, 416}, kNc);
  ASSERT_TRUE(yx);
  EXPECT_EQ(yx->layout, OnnxLayout::kYoloX);
  const auto v5 = classifyOnnxOutputs({{25200, 85}}, {640, 640}, kNc);
  ASSERT_TRUE(v5);
  EXPECT_EQ(v5->layout, OnnxLayout::kYoloV5);
  const auto v8 = classifyOnnxOutputs({{84, 8400}}, {640, 640}, kNc);
  ASSERT_TRUE(v8);
  EXPECT_EQ(v8->layout, OnnxLayout::kYoloV8);
  EXPECT_TRUE(v8->channel_major);
  EXPECT_FALSE(classifyOnnxOutputs({{1000}}, {416, 416}, kNc));
  EXPECT_FALSE(classifyOnnxOutputs({{10, 7}}, {416, 416}, kNc));
}

TEST(DetectorLayout, NanoDetOutputsArePairedByShapeNotOrder) {
  // nanodet-m_320.onnx lists: (400,80) (1600,32) (100,32) (1600,80) (100,80) (400,32).
  const auto nd = classifyOnnxOutputs({{400, 80}, {1600, 32}, {100, 32}, {1600, 80}, {100, 80}, {400, 32}}, {320, 320}, kNc);
  ASSERT_TRUE(nd);
  EXPECT_EQ(nd->layout, OnnxLayout::kNanoDet);
  ASSERT_EQ(nd->nanodet.size(), 3u);
  EXPECT_EQ(nd->nanodet[0].stride, 8);
  EXPECT_EQ(nd->nanodet[0].cls_output, 3u);
  EXPECT_EQ(nd->nanodet[0].reg_output, 1u);
  EXPECT_EQ(nd->nanodet[0].grid_w, 40);
  EXPECT_EQ(nd->nanodet[1].stride, 16);
  EXPECT_EQ(nd->nanodet[1].cls_output, 0u);
  EXPECT_EQ(nd->nanodet[1].reg_output, 5u);
  EXPECT_EQ(nd->nanodet[2].stride, 32);
  EXPECT_EQ(nd->nanodet[2].cls_output, 4u);
  EXPECT_EQ(nd->nanodet[2].reg_output, 2u);
  EXPECT_FALSE(classifyOnnxOutputs({{400, 80}, {400, 80}}, {320, 320}, kNc));  // no regression pair
}

TEST(DetectorLayout, OnnxInputSizeRejectsNonOnnx) {
  const auto dir = std::filesystem::temp_directory_path() / "canyon_test_detector_layout";
  std::filesystem::create_directories(dir);
  const auto f = dir / "garbage.onnx";
  {
    std::ofstream o(f, std::ios::binary);
    o << "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff this is not protobuf";
  }
  try {
    onnxInputSize(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), f.string());
  }
  std::filesystem::remove_all(dir);
}
