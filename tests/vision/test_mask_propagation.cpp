#include <gtest/gtest.h>

#include "vision/mask_propagation.h"

using namespace canyon::vision;

namespace {

cv::Mat boxMask(cv::Size s, const std::vector<std::pair<cv::Rect, int>>& boxes) {
  cv::Mat m(s, CV_8U, cv::Scalar(0));
  for (const auto& [r, label] : boxes) m(r).setTo(label);
  return m;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace

TEST(MaskPropagation, RegionsFollowTheirMovingAnchors) {
  const cv::Size s(320, 240);
  // Region 1: a walker box, half of its features on the walker (moving +6, +1 px), half on the
  // background (still). Region 2: a parked car whose features stay.
  const cv::Mat mask = boxMask(s, {{{50, 60, 40, 80}, 1}, {{200, 100, 60, 40}, 2}});
  std::vector<MaskAnchor> at_kf, now;
  std::unordered_set<uint64_t> moving;
  uint64_t id = 0;
  for (int i = 0; i < 6; ++i, ++id) {  // walker
    const cv::Point2f p(55.f + 5.f * static_cast<float>(i), 70.f + 9.f * static_cast<float>(i));
    at_kf.push_back({id, p});
    now.push_back({id, p + cv::Point2f(6.f, 1.f)});
    moving.insert(id);
  }
  for (int i = 0; i < 6; ++i, ++id) {  // background inside the walker box
    const cv::Point2f p(52.f + 6.f * static_cast<float>(i), 120.f + 3.f * static_cast<float>(i));
    at_kf.push_back({id, p});
    now.push_back({id, p});
  }
  for (int i = 0; i < 4; ++i, ++id) {  // parked car
    const cv::Point2f p(210.f + 10.f * static_cast<float>(i), 110.f + 5.f * static_cast<float>(i));
    at_kf.push_back({id, p});
    now.push_back({id, p});
  }
  MaskPropagationOptions o;
  o.dilate_px = 0;
  MaskPropagator prop(o);
  prop.reset(mask, at_kf);
  const cv::Mat out = prop.propagate(now, moving);
  ASSERT_EQ(prop.motions().size(), 2u);
  EXPECT_EQ(prop.motions()[0].fit, RegionFit::kSimilarity);
  EXPECT_EQ(prop.motions()[0].anchors, 6);  // only the moving ones
  const cv::Mat expect = boxMask(s, {{{56, 61, 40, 80}, 1}, {{200, 100, 60, 40}, 2}});
  EXPECT_GT(iou(out == 1, expect == 1), 0.95);
  EXPECT_GT(iou(out == 2, expect == 2), 0.95);
  // Without motion knowledge the walker box moves with the majority fit of all its anchors.
  const cv::Mat out2 = prop.propagate(now);
  EXPECT_EQ(prop.motions()[0].anchors, 12);
  EXPECT_EQ(cv::countNonZero(out2 == 2), 60 * 40);
}

TEST(MaskPropagation, FewAnchorsShiftNoneStay) {
  const cv::Size s(200, 200);
  const cv::Mat mask = boxMask(s, {{{20, 20, 30, 30}, 1}, {{120, 120, 30, 30}, 7}});
  const std::vector<MaskAnchor> kf = {{1, {30, 30}}, {2, {40, 40}}};
  MaskPropagationOptions o;
  o.dilate_px = 0;
  MaskPropagator prop(o);
  prop.reset(mask, kf);
  const cv::Mat out = prop.propagate({{1, {40, 25}}, {2, {50, 35}}});
  EXPECT_EQ(prop.motions()[0].fit, RegionFit::kShift);
  EXPECT_EQ(prop.motions()[1].fit, RegionFit::kStill);
  EXPECT_EQ(out.at<uchar>(16, 31), 1);   // (20,20)+(10,-5) -> top-left (30,15)
  EXPECT_EQ(out.at<uchar>(25, 25), 0);
  EXPECT_EQ(out.at<uchar>(130, 130), 7);
  // A region moved out of the image disappears without harm.
  const cv::Mat gone = prop.propagate({{1, {400, 30}}, {2, {410, 40}}});
  EXPECT_EQ(cv::countNonZero(gone == 1), 0);
}

TEST(MaskPropagation, DilatesForFitError) {
  const cv::Mat mask = boxMask({100, 100}, {{{40, 40, 10, 10}, 3}});
  MaskPropagator prop;  // default 2 px
  prop.reset(mask, {});
  const cv::Mat out = prop.propagate({});
  EXPECT_EQ(cv::countNonZero(out == 3), 14 * 14);
  EXPECT_TRUE(MaskPropagator().empty());
}
