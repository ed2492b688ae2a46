// The ground-truth oracle detector and the feature scoring against simulator labels.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "vision/feature_scoring.h"
#include "vision/frontend.h"
#include "vision/oracle_detector.h"
#include "frontend_test_scene.h"

using namespace canyon;
using namespace canyon::vision;
using namespace canyon::vision::test;
namespace fs = std::filesystem;

namespace {

constexpr uint16_t kMover = 7, kParked = 9, kPerson = 12;

// Still camera: a textured box (object 7, moving car) moving 3 px per frame to the right, a
// parked car (object 9) standing still, a static person far away (object 12, 4 px).
struct Scene {
  StereoFrame frame;
  cv::Mat label;  // CV_16U
};
Scene sceneFrame(int i) {
  static const cv::Mat bg = texture({320, 240}, 11), mover = texture({60, 60}, 12), parked = texture({70, 50}, 13);
  Scene s;
  s.frame.index = static_cast<std::size_t>(i);
  s.frame.stamp_ns = 1'000'000'000LL + i * 100'000'000LL;
  s.frame.left = bg.clone();
  s.label = cv::Mat::zeros(bg.size(), CV_16U);
  const cv::Rect pb(220, 150, 70, 50), mb(40 + 3 * i, 60, 60, 60), person(300, 20, 2, 2);
  parked.copyTo(s.frame.left(pb));
  s.label(pb).setTo(kParked);
  mover.copyTo(s.frame.left(mb));
  s.label(mb).setTo(kMover);
  s.label(person).setTo(kPerson);
  return s;
}

ObjectTable objects() {
  return {{kMover, {kMover, "car", 2, true}}, {kParked, {kParked, "car", 2, false}}, {kPerson, {kPerson, "person", 0, false}}};
}

fs::path writeDataset(const std::string& name, int frames) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "labels" / "cam0");
  std::ofstream(dir / "labels" / "object_list.csv") << "#object_id,class,coco_id,moving,length_m,width_m,height_m\n"
                                                     << "7,car,2,1,4.5,1.8,1.5\n9,car,2,0,4.5,1.8,1.5\n"
                                                     << "12,person,0,0,0.5,0.5,1.8\n";
  for (int i = 0; i < frames; ++i) {
    const Scene s = sceneFrame(i);
    cv::imwrite((dir / "labels" / "cam0" / (std::to_string(s.frame.stamp_ns) + ".png")).string(), s.label);
  }
  return dir;
}

}  // namespace

TEST(OracleDetector, ReportsEveryDynamicObjectWithItsPixelsOrBox) {
  const Scene s = sceneFrame(2);
  OracleOptions o;
  const DetectionResult r = oracleDetections(s.label, objects(), o);
  ASSERT_EQ(r.detections.size(), 3u);  // moving and parked alike, by object id
  EXPECT_EQ(r.detections[0].class_name, "car");
  EXPECT_EQ(r.detections[0].box, cv::Rect2f(46, 60, 60, 60));
  EXPECT_EQ(r.detections[1].box, cv::Rect2f(220, 150, 70, 50));
  EXPECT_EQ(r.mask.at<uchar>(90, 70), 1);
  EXPECT_EQ(r.mask.at<uchar>(170, 250), 2);
  EXPECT_EQ(r.mask.at<uchar>(21, 301), 3);
  EXPECT_EQ(cv::countNonZero(r.mask), 3600 + 3500 + 4);

  o.moving_only = true;
  const DetectionResult m = oracleDetections(s.label, objects(), o);
  ASSERT_EQ(m.detections.size(), 1u);
  EXPECT_EQ(cv::countNonZero(m.mask), 3600);

  o.moving_only = false;
  o.min_pixels = 10;                    // the 4-pixel person is below it
  o.dynamic_classes = {"car", "bus"};   // and not a wanted class anyway
  o.shape = OracleShape::kBoxes;
  cv::Mat diagonal = cv::Mat::zeros(40, 40, CV_16U);
  for (int k = 5; k < 30; ++k) diagonal.at<uint16_t>(k, k) = kParked;  // 25 pixels, 25x25 box
  const DetectionResult b = oracleDetections(diagonal, objects(), o);
  ASSERT_EQ(b.detections.size(), 1u);
  EXPECT_EQ(cv::countNonZero(b.mask), 25 * 25);
}

TEST(OracleDetector, ReadsTheDatasetByStamp) {
  const fs::path dir = writeDataset("canyon_oracle_by_stamp", 2);
  OracleDetector det(dir);
  EXPECT_EQ(det.objects().size(), 3u);
  const Scene s = sceneFrame(1);
  const DetectionResult r = det.detectAt(s.frame.stamp_ns, s.frame.left);
  EXPECT_EQ(r.stamp_ns, s.frame.stamp_ns);
  EXPECT_EQ(r.detections.size(), 3u);
  EXPECT_EQ(r.mask.at<uchar>(90, 44), 1);  // the mover has moved 3 px
  EXPECT_THROW(det.detect(s.frame.left), std::logic_error);
  EXPECT_THROW(det.detectAt(5, s.frame.left), InputError);  // no label image for that stamp
  std::ofstream(dir / "labels" / "object_list.csv") << "#header\n7,car,x,1\n";
  EXPECT_THROW(OracleDetector{dir}, InputError);
  fs::remove_all(dir);
}

TEST(FeatureScoring, TruthOfAPixel) {
  const Scene s = sceneFrame(0);
  const ObjectTable obj = objects();
  EXPECT_EQ(featureTruth(s.label, {70.f, 90.f}, obj), FeatureTruth::kMoving);
  EXPECT_EQ(featureTruth(s.label, {250.f, 170.f}, obj), FeatureTruth::kParked);
  EXPECT_EQ(featureTruth(s.label, {300.f, 20.f}, obj), FeatureTruth::kStaticObject);  // a standing person
  EXPECT_EQ(featureTruth(s.label, {10.f, 10.f}, obj), FeatureTruth::kScene);
  ScoringOptions b;
  b.border_px = 2;
  EXPECT_EQ(featureTruth(s.label, {41.f, 90.f}, obj, b), FeatureTruth::kBorder);
  EXPECT_EQ(featureTruth(s.label, {44.f, 90.f}, obj, b), FeatureTruth::kMoving);
}

// The oracle reports the parked car too; the dual validation must keep it and flag the mover.
TEST(FeatureScoring, MovingBoxFlaggedParkedBoxKept) {
  constexpr int kFrames = 8;
  const fs::path dir = writeDataset("canyon_oracle_scoring", kFrames);
  OracleDetector det(dir);
  FrontendOptions o;
  o.tracker.max_features = 300;
  o.tracker.min_distance_px = 8;
  Frontend fe(kCam, std::nullopt, Eigen::Isometry3d::Identity(), o);
  ScoringOptions so;
  so.border_px = 3;
  DynamicScore score;
  for (int i = 0; i < kFrames; ++i) {
    const Scene s = sceneFrame(i);
    const FrontendFrame out = fe.process(s.frame, det.detectAt(s.frame.stamp_ns, s.frame.left).mask);
    scoreFrame(out, readLabelImage(dir, s.frame.stamp_ns), det.objects(), so, score);
  }
  fs::remove_all(dir);
  std::printf("movers %ld, parked %ld: precision %.3f recall %.3f parked kept %.3f\n", score.moving(), score.parked(),
              score.precision(), score.recall(), score.parkedKept());
  EXPECT_GE(score.moving(), 15);
  EXPECT_GE(score.parked(), 15);
  EXPECT_GE(score.precision(), 0.95);
  EXPECT_GE(score.recall(), 0.9);
  EXPECT_GE(score.parkedKept(), 0.9);
  // The detector alone rejects the parked car with the mover.
  EXPECT_DOUBLE_EQ(score.detectorParkedKept(), 0.0);
  EXPECT_DOUBLE_EQ(score.detectorRecall(), 1.0);
  EXPECT_LT(score.detectorPrecision(), 0.7);
}
