#pragma once
// Runs a Detector on keyframes in its own thread, so that tracking never waits for a forward
// pass longer than it chooses to.
//
//   front-end --submit(stamp, image)--> [queue of 1, newest wins] --> worker thread: detect()
//             <--waitFor(stamp, budget)-- [result slot: latest result] <--+--> callback
//
// The queue holds one frame: a keyframe submitted while an older one still waits replaces it
// (the older one is counted as replaced and will never get a result) -- a detector that falls
// behind skips frames instead of adding latency. The frame being processed is not interrupted.
// The thread is started once in the constructor and stopped by close() (also the destructor):
// the waiting frame is discarded, the one in progress finishes, the thread is joined.
//
// Synchronous mode runs detect() inside submit(), in the caller's thread: a replay is then
// deterministic and a test needs no timing.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "vision/detection.h"
#include "vision/detector.h"

namespace canyon::vision {

class DetectorWorker {
 public:
  enum class Mode { kThreaded, kSynchronous };
  /// Called with each finished result, in the worker thread (threaded mode) or inside submit()
  /// (synchronous mode). Must not call back into the worker's submit() or close().
  using Callback = std::function<void(const DetectionResult&)>;

  struct Stats {
    std::uint64_t submitted = 0;  ///< frames accepted by submit()
    std::uint64_t processed = 0;  ///< detect() calls that returned a result
    std::uint64_t replaced = 0;   ///< waiting frames overwritten by a newer one
    std::uint64_t failed = 0;     ///< detect() calls that threw (see lastError())
    std::uint64_t discarded = 0;  ///< waiting frame dropped by close()
  };

  explicit DetectorWorker(std::unique_ptr<Detector> detector, Mode mode = Mode::kThreaded,
                          Callback on_result = {});
  ~DetectorWorker();
  DetectorWorker(const DetectorWorker&) = delete;
  DetectorWorker& operator=(const DetectorWorker&) = delete;

  /// Queues a keyframe (the pixels are copied). Returns false once closed.
  bool submit(std::int64_t stamp_ns, const cv::Mat& image);

  /// The result of the frame with this stamp, waiting at most budget_ms for it. Returns at once
  /// with nullopt when that frame can no longer produce a result (never submitted, replaced,
  /// failed, discarded) or has been superseded in the result slot by a newer one.
  std::optional<DetectionResult> waitFor(std::int64_t stamp_ns, double budget_ms);

  /// The most recent result, if any.
  std::optional<DetectionResult> latest() const;

  /// Stops accepting frames, discards the waiting one, lets the one in progress finish and joins
  /// the thread. Idempotent.
  void close();

  Stats stats() const;
  std::string lastError() const;  ///< what() of the last failed detect(); empty if none
  std::string detectorName() const { return detector_name_; }

 private:
  struct Frame {
    std::int64_t stamp_ns = 0;
    cv::Mat image;
  };
  void run();                   // thread body
  void process(Frame frame);    // detect one frame, publish its result; mutex_ not held
  bool mayStillArrive(std::int64_t stamp_ns) const;  // mutex_ held

  std::unique_ptr<Detector> detector_;
  const std::string detector_name_;
  const Mode mode_;
  Callback on_result_;

  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;   // worker waits: a frame queued or closed
  std::condition_variable result_ready_;  // waitFor waits: a result published or a frame gone
  std::optional<Frame> pending_;
  std::optional<std::int64_t> in_progress_;
  std::optional<DetectionResult> latest_;
  bool closed_ = false;  // guarded by mutex_, never read without it
  Stats stats_;
  std::string last_error_;
  std::mutex close_mutex_;  // serialises close() so the thread is joined exactly once

  std::thread thread_;  // last: started after every other member exists
};

}  // namespace canyon::vision
