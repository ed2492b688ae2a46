// DetectorWorker: newest-wins queue, latency budget, callback, failures, shutdown, and the
// synchronous mode. A fake detector blocks inside detect() on a gate the test opens, so the
// tests synchronise on condition variables, not on sleeps.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "vision/detector_worker.h"

using namespace canyon::vision;
using Clock = std::chrono::steady_clock;

namespace {

/// Holds the fake detector inside detect() until released; records which frames entered.
class Gate {
 public:
  void enter(std::int64_t id) {
    std::unique_lock lock(m_);
    entered_.push_back(id);
    cv_.notify_all();
    cv_.wait(lock, [&] { return passes_ > 0; });
    --passes_;
  }
  void release(int n = 1) {
    std::lock_guard lock(m_);
    passes_ += n;
    cv_.notify_all();
  }
  void waitEntered(std::size_t n) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return entered_.size() >= n; });
  }
  std::vector<std::int64_t> entered() {
    std::lock_guard lock(m_);
    return entered_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::int64_t> entered_;
  int passes_ = 0;
};

/// The frame id travels in the image (a 1x1 CV_32S); the result carries it back as a score.
cv::Mat frame(int id) { return cv::Mat(1, 1, CV_32S, cv::Scalar(id)); }

class FakeDetector : public Detector {
 public:
  explicit FakeDetector(Gate* gate) : gate_(gate) {}
  DetectionResult detect(const cv::Mat& img) override {
    const int id = img.at<int>(0, 0);
    if (gate_) gate_->enter(id);
    if (id == 13) throw std::runtime_error("unlucky frame");
    DetectionResult r;
    Detection d;
    d.class_name = "person";
    d.score = static_cast<float>(id);
    r.detections.push_back(d);
    r.mask = cv::Mat::zeros(2, 2, CV_8U);
    return r;
  }
  std::string name() const override { return "fake"; }

 private:
  Gate* gate_;
};

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

TEST(DetectorWorker, NewestFrameReplacesTheWaitingOne) {
  Gate gate;
  DetectorWorker w(std::make_unique<FakeDetector>(&gate));
  EXPECT_EQ(w.detectorName(), "fake");
  ASSERT_TRUE(w.submit(1, frame(1)));
  gate.waitEntered(1);  // frame 1 is in detect(); the queue is empty
  ASSERT_TRUE(w.submit(2, frame(2)));
  ASSERT_TRUE(w.submit(3, frame(3)));  // replaces 2
  EXPECT_EQ(w.stats().replaced, 1u);

  // Frame 2 can never get a result: waitFor gives up at once instead of spending its budget.
  const auto t0 = Clock::now();
  EXPECT_FALSE(w.waitFor(2, 60000.0));
  EXPECT_LT(msSince(t0), 30000.0);

  gate.release(2);
  const auto r3 = w.waitFor(3, 60000.0);
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->stamp_ns, 3);
  EXPECT_FLOAT_EQ(r3->detections.at(0).score, 3.0f);
  EXPECT_EQ(gate.entered(), (std::vector<std::int64_t>{1, 3}));
  EXPECT_FALSE(w.waitFor(1, 60000.0));  // superseded in the result slot by 3
  ASSERT_TRUE(w.latest());
  EXPECT_EQ(w.latest()->stamp_ns, 3);
  const auto s = w.stats();
  EXPECT_EQ(s.submitted, 3u);
  EXPECT_EQ(s.processed, 2u);
  EXPECT_EQ(s.failed, 0u);
}

TEST(DetectorWorker, BudgetExpiresThenResultArrives) {
  Gate gate;
  DetectorWorker w(std::make_unique<FakeDetector>(&gate));
  ASSERT_TRUE(w.submit(7, frame(7)));
  gate.waitEntered(1);
  const auto t0 = Clock::now();
  EXPECT_FALSE(w.waitFor(7, 40.0));  // detector held: the budget runs out
  EXPECT_GE(msSince(t0), 39.0);
  EXPECT_FALSE(w.waitFor(7, 0.0));   // zero budget: a poll
  gate.release();
  const auto r = w.waitFor(7, 60000.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stamp_ns, 7);
  EXPECT_TRUE(w.waitFor(7, 0.0));    // still in the slot
  EXPECT_FALSE(w.waitFor(8, 60000.0));  // never submitted: no wait
}

TEST(DetectorWorker, CallbackSeesEveryResultInOrder) {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::int64_t> seen;
  DetectorWorker w(std::make_unique<FakeDetector>(nullptr), DetectorWorker::Mode::kThreaded,
                   [&](const DetectionResult& r) {
                     std::lock_guard lock(m);
                     seen.push_back(r.stamp_ns);
                     cv.notify_all();
                   });
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(w.submit(i, frame(i)));
    ASSERT_TRUE(w.waitFor(i, 60000.0));  // one at a time: nothing is replaced
  }
  std::unique_lock lock(m);
  cv.wait(lock, [&] { return seen.size() == 5; });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
}

TEST(DetectorWorker, FailedFrameIsReportedAndTheThreadGoesOn) {
  DetectorWorker w(std::make_unique<FakeDetector>(nullptr));
  ASSERT_TRUE(w.submit(13, frame(13)));
  EXPECT_FALSE(w.waitFor(13, 60000.0));  // returns when the failure is known
  EXPECT_EQ(w.stats().failed, 1u);
  EXPECT_NE(w.lastError().find("unlucky"), std::string::npos);
  ASSERT_TRUE(w.submit(14, frame(14)));
  EXPECT_TRUE(w.waitFor(14, 60000.0));
}

TEST(DetectorWorker, CloseDiscardsTheWaitingFrameAndFinishesTheCurrentOne) {
  Gate gate;
  DetectorWorker w(std::make_unique<FakeDetector>(&gate));
  ASSERT_TRUE(w.submit(1, frame(1)));
  gate.waitEntered(1);
  ASSERT_TRUE(w.submit(2, frame(2)));
  auto closing = std::async(std::launch::async, [&] { w.close(); });  // blocks on frame 1
  EXPECT_FALSE(w.waitFor(2, 60000.0));  // wakes when close() drops frame 2
  gate.release();
  closing.get();  // joined
  EXPECT_FALSE(w.submit(3, frame(3)));
  const auto s = w.stats();
  EXPECT_EQ(s.discarded, 1u);
  EXPECT_EQ(s.processed, 1u);
  EXPECT_EQ(gate.entered(), (std::vector<std::int64_t>{1}));
  ASSERT_TRUE(w.latest());
  EXPECT_EQ(w.latest()->stamp_ns, 1);
  w.close();  // idempotent
}

TEST(DetectorWorker, DestructorWithWorkPendingDoesNotHang) {
  Gate gate;
  gate.release(1000);
  {
    DetectorWorker w(std::make_unique<FakeDetector>(&gate));
    for (int i = 0; i < 50; ++i) w.submit(i, frame(i));
  }  // close() + join with a frame possibly waiting and one possibly in detect()
  SUCCEED();
}

TEST(DetectorWorker, SynchronousModeIsDeterministic) {
  std::vector<std::int64_t> seen;
  DetectorWorker w(std::make_unique<FakeDetector>(nullptr), DetectorWorker::Mode::kSynchronous,
                   [&](const DetectionResult& r) { seen.push_back(r.stamp_ns); });
  for (int i = 1; i <= 3; ++i) {
    ASSERT_TRUE(w.submit(100 + i, frame(i)));
    const auto r = w.waitFor(100 + i, 0.0);  // already there: detect() ran inside submit()
    ASSERT_TRUE(r);
    EXPECT_FLOAT_EQ(r->detections.at(0).score, static_cast<float>(i));
  }
  EXPECT_EQ(seen, (std::vector<std::int64_t>{101, 102, 103}));
  const auto s = w.stats();
  EXPECT_EQ(s.processed, 3u);
  EXPECT_EQ(s.replaced, 0u);
  w.close();
  EXPECT_FALSE(w.submit(104, frame(4)));
}

TEST(DetectorWorker, RejectsNullDetector) {
  EXPECT_THROW(DetectorWorker(nullptr), std::invalid_argument);
}
