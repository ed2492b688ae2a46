// Every staged backend on the real reference images, default options: the bus and two
// pedestrians in bus.jpg, cars in the grey KITTI frame and in the Cityscapes frame.
// Skipped when the shared models or images are absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/data_paths.h"
#include "vision/detector.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

struct Backend {
  const char* name;
  const char* path;  // relative to the models root
  bool segmenter;
};

const Backend kBackends[] = {
    {"YoloFastest11", "yolo-fastest-1.1_coco/yolo-fastest-1.1.cfg", false},
    {"YoloFastest11Xl", "yolo-fastest-1.1_coco/yolo-fastest-1.1-xl.cfg", false},
    {"FastestDet512", "fastestdet_coco/FastestDet_512_hpc203.onnx", false},
    {"FastestDet352", "fastestdet_coco/FastestDet_352_orig.onnx", false},
    {"NanoDetM320", "nanodet-m_coco/nanodet-m_320.onnx", false},
    {"NanoDetM416", "nanodet-m_coco/nanodet-m_416.onnx", false},
    {"YoloXNano416", "yolox-nano_coco/yolox_nano_416.onnx", false},
    {"ENet", "enet_cityscapes/enet_cityscapes_640x320_cpu.net", true},
};

std::optional<std::filesystem::path> camera(const std::string& rel) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root || !std::filesystem::exists(*root / "camera" / rel)) return std::nullopt;
  return *root / "camera" / rel;
}

std::vector<Detection> ofClass(const DetectionResult& r, const std::string& name) {
  std::vector<Detection> out;
  for (const auto& d : r.detections)
    if (d.class_name == name) out.push_back(d);
  return out;
}

bool anyContains(const std::vector<Detection>& ds, cv::Point2f p) {
  return std::any_of(ds.begin(), ds.end(), [&](const Detection& d) { return d.box.contains(p); });
}

std::string describe(const DetectionResult& r) {
  std::string s;
  for (const auto& d : r.detections)
    s += d.class_name + "(" + std::to_string(d.score).substr(0, 4) + ") ";
  return s;
}

class DetectorOnRealImages : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    const auto models = modelsRoot(CANYON_SOURCE_DIR);
    bus_ = camera("street_images/bus.jpg");
    kitti_ = camera("kitti_odometry00/stereo_left.png");
    city_ = camera("street_images/cityscapes_frankfurt_000000_001236_leftImg8bit.png");
    if (!models || !std::filesystem::exists(*models / GetParam().path) || !bus_ || !kitti_ || !city_)
      GTEST_SKIP() << "skipped: data not found";
    DetectorOptions o;
    o.model_path = (*models / GetParam().path).string();
    detector_ = makeDetector(o);
  }
  DetectionResult run(const std::filesystem::path& image) {
    // IMREAD_UNCHANGED: the KITTI frame stays single-channel; the detector must cope.
    const cv::Mat img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
    EXPECT_FALSE(img.empty());
    DetectionResult r = detector_->detect(img);
    EXPECT_EQ(r.mask.size(), img.size());
    EXPECT_EQ(r.mask.type(), CV_8U);
    EXPECT_GT(r.forward_ms, 0.0);
    for (const auto& d : r.detections) {
      EXPECT_GE(d.box.x, 0.0f);
      EXPECT_GE(d.box.y, 0.0f);
      EXPECT_LE(d.box.x + d.box.width, static_cast<float>(img.cols) + 1e-3f);
      EXPECT_LE(d.box.y + d.box.height, static_cast<float>(img.rows) + 1e-3f);
      EXPECT_GT(d.score, 0.0f);
      EXPECT_LE(d.score, 1.0f + 1e-5f);
    }
    return r;
  }
  std::unique_ptr<Detector> detector_;
  std::optional<std::filesystem::path> bus_, kitti_, city_;
};

}  // namespace

TEST_P(DetectorOnRealImages, BusAndPedestriansInBusJpg) {
  const DetectionResult r = run(*bus_);
  SCOPED_TRACE(detector_->name() + ": " + describe(r));
  const float w = 810.0f, h = 1080.0f;
  const cv::Point2f torso_left(136, 560), torso_middle(270, 560);  // the two front pedestrians
  const auto buses = ofClass(r, "bus");
  const auto persons = ofClass(r, "person");
  ASSERT_FALSE(buses.empty());
  ASSERT_GE(persons.size(), GetParam().segmenter ? 1u : 2u);
  if (GetParam().segmenter) {
    // Regions, not instances: the two front pedestrians touch and may form one region.
    EXPECT_TRUE(anyContains(persons, torso_left));
    EXPECT_TRUE(anyContains(persons, torso_middle));
    EXPECT_EQ(r.mask.at<uchar>(cv::Point(torso_left)), 255);
    return;
  }
  // The bus fills much of the frame: wide, and roughly the middle half of the rows.
  const auto big = *std::max_element(buses.begin(), buses.end(),
                                     [](const Detection& a, const Detection& b) { return a.box.area() < b.box.area(); });
  EXPECT_GT(big.box.width, 0.7f * w);
  EXPECT_GT(big.box.area(), 0.3f * w * h);
  EXPECT_NEAR(big.box.y + big.box.height / 2, 0.47f * h, 0.1f * h);
  // At least two full-height pedestrians, and both front ones covered.
  const auto tall = std::count_if(persons.begin(), persons.end(), [&](const Detection& d) { return d.box.height > 0.25f * h; });
  EXPECT_GE(tall, 2);
  EXPECT_TRUE(anyContains(persons, torso_left));
  EXPECT_TRUE(anyContains(persons, torso_middle));
  // Mask: the pedestrian in front keeps its own label over the bus.
  const uchar m = r.mask.at<uchar>(cv::Point(torso_left));
  ASSERT_GT(m, 0);
  EXPECT_EQ(r.detections[static_cast<std::size_t>(m - 1)].class_name, "person");
  EXPECT_GT(r.mask.at<uchar>(cv::Point2f(600, 450)), 0);  // bus side, away from the people
}

TEST_P(DetectorOnRealImages, CarsInGreyKittiFrame) {
  const DetectionResult r = run(*kitti_);
  SCOPED_TRACE(detector_->name() + ": " + describe(r));
  const auto cars = ofClass(r, "car");
  ASSERT_FALSE(cars.empty());
  // At least one plausible car: on the road band of this 1241x376 frame, not a giant box.
  EXPECT_TRUE(std::any_of(cars.begin(), cars.end(), [](const Detection& d) {
    const float cy = d.box.y + d.box.height / 2;
    return cy > 120.0f && cy < 330.0f && d.box.height > 15.0f && d.box.height < 300.0f;
  }));
}

TEST_P(DetectorOnRealImages, CarsInCityscapesFrame) {
  const DetectionResult r = run(*city_);
  SCOPED_TRACE(detector_->name() + ": " + describe(r));
  const auto cars = ofClass(r, "car");
  ASSERT_FALSE(cars.empty());
  // The large parked car on the right (x 1570..2048, y 255..760) is found and masked.
  EXPECT_TRUE(anyContains(cars, {1800, 500}));
  EXPECT_GT(r.mask.at<uchar>(cv::Point(1800, 500)), 0);
  EXPECT_EQ(r.mask.at<uchar>(cv::Point(1000, 800)), 0);  // the road ahead is free
}

INSTANTIATE_TEST_SUITE_P(AllBackends, DetectorOnRealImages, ::testing::ValuesIn(kBackends),
                         [](const ::testing::TestParamInfo<Backend>& i) { return std::string(i.param.name); });
