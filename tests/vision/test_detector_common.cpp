// Letterbox mapping, NMS, the box mask, class-name handling and the segmenter tiling plan.
#include <gtest/gtest.h>

#include <random>

#include "common/diagnostics.h"
#include "vision/coco_names.h"
#include "vision/detector_common.h"
#include "vision/detector_options.h"
#include "vision/segmenter_tiling.h"

using namespace canyon;
using namespace canyon::vision;

TEST(DetectorLetterbox, RoundTripMapsImagePointsBack) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const cv::Size image : {cv::Size(810, 1080), cv::Size(1241, 376), cv::Size(752, 480), cv::Size(320, 320)}) {
    for (const bool letterbox : {false, true}) {
      for (const PadPlacement pad : {PadPlacement::kCentre, PadPlacement::kTopLeft}) {
        const InputTransform t = fitTransform(image, {416, 416}, letterbox, pad);
        for (int i = 0; i < 50; ++i) {
          const cv::Point2d p(u(rng) * image.width, u(rng) * image.height);
          const cv::Point2d back = t.toImage(t.toInput(p));
          EXPECT_NEAR(back.x, p.x, 1e-9);
          EXPECT_NEAR(back.y, p.y, 1e-9);
        }
      }
    }
  }
}

TEST(DetectorLetterbox, ImageCornersLandOnTheResizedRegion) {
  // 810x1080 portrait into 416x416: 312x416 centred, 52 px of padding left and right.
  const InputTransform c = fitTransform({810, 1080}, {416, 416}, true, PadPlacement::kCentre);
  EXPECT_EQ(c.resized, cv::Size(312, 416));
  EXPECT_EQ(c.pad_x, 52);
  EXPECT_EQ(c.pad_y, 0);
  EXPECT_NEAR(c.toInput({0, 0}).x, 52.0, 1e-9);
  EXPECT_NEAR(c.toInput({810, 1080}).x, 52.0 + 312.0, 1e-9);
  EXPECT_NEAR(c.toInput({810, 1080}).y, 416.0, 1e-9);
  // YOLOX pads at the bottom/right only.
  const InputTransform tl = fitTransform({1241, 376}, {416, 416}, true, PadPlacement::kTopLeft);
  EXPECT_EQ(tl.pad_x, 0);
  EXPECT_EQ(tl.pad_y, 0);
  EXPECT_EQ(tl.resized.width, 416);
  EXPECT_EQ(tl.resized.height, 126);
  // A box drawn in input pixels comes back in image pixels.
  const cv::Rect2f in_box(52.0f + 31.2f, 41.6f, 62.4f, 83.2f);  // image (81,108)-(243,324)
  const cv::Rect2f img_box = c.boxToImage(in_box);
  EXPECT_NEAR(img_box.x, 81.0, 1e-3);
  EXPECT_NEAR(img_box.y, 108.0, 1e-3);
  EXPECT_NEAR(img_box.width, 162.0, 1e-3);
  EXPECT_NEAR(img_box.height, 216.0, 1e-3);
}

TEST(DetectorLetterbox, ApplyPadsWithTheGivenValue) {
  const cv::Mat img(100, 50, CV_8UC3, cv::Scalar(10, 20, 30));
  const InputTransform t = fitTransform(img.size(), {64, 64}, true, PadPlacement::kCentre);
  const cv::Mat in = applyTransform(img, t, {64, 64}, cv::Scalar(114, 114, 114));
  ASSERT_EQ(in.size(), cv::Size(64, 64));
  EXPECT_EQ(in.at<cv::Vec3b>(32, 0), cv::Vec3b(114, 114, 114));   // padding
  EXPECT_EQ(in.at<cv::Vec3b>(32, 32), cv::Vec3b(10, 20, 30));     // image
}

TEST(DetectorNms, SuppressesOverlapsWithinAClassOnly) {
  std::vector<Candidate> c = {
      {0, 0.9f, {0, 0, 100, 100}},
      {0, 0.8f, {10, 10, 100, 100}},    // IoU 0.68 with the first: suppressed
      {1, 0.7f, {10, 10, 100, 100}},    // other class: kept
      {0, 0.6f, {200, 200, 50, 50}},    // no overlap: kept
      {0, 0.95f, {60, 60, 100, 100}},   // IoU 0.087 with the 0.9 one: both kept
  };
  const auto kept = nonMaxSuppression(c, 0.45f, 100);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.95f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[2].score, 0.7f);
  EXPECT_EQ(kept[2].class_id, 1);
  EXPECT_FLOAT_EQ(kept[3].score, 0.6f);
}

TEST(DetectorNms, ChainIsResolvedGreedilyByScore) {
  // 0.9 suppresses 0.7 (IoU 0.43); 0.5 overlaps only the suppressed 0.7 (IoU 0.54), so it stays.
  std::vector<Candidate> c = {{0, 0.5f, {80, 0, 100, 100}}, {0, 0.9f, {0, 0, 100, 100}}, {0, 0.7f, {40, 0, 100, 100}}};
  const auto kept = nonMaxSuppression(c, 0.3f, 100);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.5f);
}

TEST(DetectorNms, IouAndLimits) {
  EXPECT_FLOAT_EQ(iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0f);
  EXPECT_FLOAT_EQ(iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0f / 150.0f);
  EXPECT_FLOAT_EQ(iou({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0f);
  std::vector<Candidate> many;
  for (int i = 0; i < 20; ++i) {
    const auto fi = static_cast<float>(i);
    many.push_back({0, 0.01f * fi, {fi * 20.0f, 0, 10, 10}});
  }
  const auto kept = nonMaxSuppression(many, 0.5f, 5);
  ASSERT_EQ(kept.size(), 5u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.19f);
  EXPECT_TRUE(nonMaxSuppression({}, 0.5f, 5).empty());
}

TEST(DetectorMask, DynamicBoxesAreLabelledByIndexSmallerOnTop) {
  const std::vector<std::string> names = {"person", "bus", "traffic light"};
  const std::vector<bool> dynamic = {true, true, false};
  const std::vector<Candidate> kept = {
      {0, 0.9f, {20, 20, 10, 30}},     // person in front of the bus
      {1, 0.8f, {0, 0, 80, 60}},       // bus
      {2, 0.7f, {85, 0, 10, 10}},      // traffic light: not dynamic, not in the mask
      {0, 0.6f, {90, 50, 40, 40}},     // partly outside a 100x80 image: clipped
  };
  const DetectionResult r = makeBoxResult(kept, {100, 80}, names, dynamic);
  ASSERT_EQ(r.detections.size(), 4u);
  EXPECT_EQ(r.detections[0].class_name, "person");
  EXPECT_TRUE(r.detections[1].dynamic_class);
  EXPECT_FALSE(r.detections[2].dynamic_class);
  EXPECT_FLOAT_EQ(r.detections[3].box.width, 10.0f);
  EXPECT_FLOAT_EQ(r.detections[3].box.height, 30.0f);
  ASSERT_EQ(r.mask.size(), cv::Size(100, 80));
  EXPECT_EQ(r.mask.at<uchar>(25, 25), 1);   // person on top of the bus
  EXPECT_EQ(r.mask.at<uchar>(5, 5), 2);     // bus
  EXPECT_EQ(r.mask.at<uchar>(5, 90), 0);    // traffic light
  EXPECT_EQ(r.mask.at<uchar>(70, 95), 4);   // clipped person
  EXPECT_EQ(r.mask.at<uchar>(70, 50), 0);
}

TEST(DetectorMask, LabelIsCappedAt254) {
  std::vector<Candidate> kept;
  for (int i = 0; i < 300; ++i) kept.push_back({0, 0.5f, {static_cast<float>(i), 0, 1, 1}});
  const DetectionResult r = makeBoxResult(kept, {300, 1}, {"person"}, {true});
  EXPECT_EQ(r.mask.at<uchar>(0, 10), 11);
  EXPECT_EQ(r.mask.at<uchar>(0, 299), 254);
}

TEST(DetectorClasses, PaperDefaultsMapOntoCoco) {
  const DetectorOptions o;
  EXPECT_EQ(o.dynamic_classes.size(), 19u);
  EXPECT_EQ(cocoClassNames().size(), 80u);
  const auto flags = classFlags(cocoClassNames(), o.dynamic_classes, "k");
  EXPECT_EQ(std::count(flags.begin(), flags.end(), true), 19);
  EXPECT_TRUE(flags[0]);    // person
  EXPECT_TRUE(flags[3]);    // motorcycle
  EXPECT_TRUE(flags[23]);   // giraffe
  EXPECT_FALSE(flags[9]);   // traffic light
  EXPECT_FALSE(flags[24]);  // backpack
  const auto seg = classFlags(cityscapesClassNames(), o.segmenter_dynamic_classes, "k");
  EXPECT_EQ(std::count(seg.begin(), seg.end(), true), 8);
  EXPECT_FALSE(seg[1]);  // road
  EXPECT_TRUE(seg[13]);  // rider
}

TEST(DetectorClasses, DarknetSpellingsAndUnknownNames) {
  EXPECT_EQ(canonicalClassName("Motorbike"), "motorcycle");
  EXPECT_EQ(canonicalClassName("aeroplane"), "airplane");
  const std::vector<std::string> darknet = {"person", "motorbike", "aeroplane"};
  const auto f = classFlags(darknet, {"motorcycle", "airplane"}, "k");
  EXPECT_EQ(f, (std::vector<bool>{false, true, true}));
  try {
    classFlags(cocoClassNames(), {"person", "unicorn"}, "detector.dynamic_classes");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("detector.dynamic_classes"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("unicorn"), std::string::npos);
  }
}

TEST(DetectorOptionsValidate, NamesTheField) {
  DetectorOptions o;
  EXPECT_THROW(o.validate(), UsageError);  // no model
  o.model_path = "x.onnx";
  EXPECT_NO_THROW(o.validate());
  o.conf_threshold = 1.5f;
  try {
    o.validate();
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("conf_threshold"), std::string::npos);
  }
  o.conf_threshold = 0.3f;
  o.input_width = 320;  // height missing
  EXPECT_THROW(o.validate(), UsageError);
}

TEST(SegmenterTiling, OneStretchedTileNearTheInputShape) {
  const auto t = planSegmenterTiles({2048, 1024}, {640, 320}, 1.5);
  ASSERT_EQ(t.tiles.size(), 1u);
  EXPECT_EQ(t.canvas, cv::Size(640, 320));
  EXPECT_DOUBLE_EQ(t.scale_x, 640.0 / 2048.0);
}

TEST(SegmenterTiling, PortraitImageGetsOverlappingLandscapeTiles) {
  const auto t = planSegmenterTiles({810, 1080}, {640, 320}, 1.5);
  ASSERT_EQ(t.tiles.size(), 3u);  // 405-row tiles cover 1080 rows
  EXPECT_TRUE(t.vertical);
  EXPECT_EQ(t.tiles[0], cv::Rect(0, 0, 810, 405));
  EXPECT_EQ(t.tiles[2].y + t.tiles[2].height, 1080);
  EXPECT_EQ(t.own_begin.front(), 0);
  EXPECT_EQ(t.own_end.back(), t.canvas.height);
  for (std::size_t i = 1; i < t.tiles.size(); ++i) {
    EXPECT_EQ(t.own_begin[i], t.own_end[i - 1]);  // the canvas is shared out without gaps
    EXPECT_LT(t.tiles[i].y, t.tiles[i - 1].y + t.tiles[i - 1].height);  // tiles overlap
  }
  // Each tile keeps the input's 2:1 shape, i.e. it is scaled without distortion.
  for (const auto& r : t.tiles) EXPECT_NEAR(static_cast<double>(r.width) / r.height, 2.0, 0.01);
}

TEST(SegmenterTiling, WideImageTilesSideBySide) {
  const auto t = planSegmenterTiles({1241, 376}, {640, 320}, 1.5);
  ASSERT_EQ(t.tiles.size(), 2u);
  EXPECT_FALSE(t.vertical);
  EXPECT_EQ(t.tiles[1].x + t.tiles[1].width, 1241);
  EXPECT_EQ(planSegmenterTiles({1241, 376}, {640, 320}, 0.0).tiles.size(), 1u);  // never tile
}
