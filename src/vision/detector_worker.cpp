#include "vision/detector_worker.h"

#include <chrono>
#include <exception>
#include <stdexcept>
#include <utility>

namespace canyon::vision {

DetectorWorker::DetectorWorker(std::unique_ptr<Detector> detector, Mode mode, Callback on_result)
    : detector_(std::move(detector)),
      detector_name_(detector_ ? detector_->name() : std::string()),
      mode_(mode),
      on_result_(std::move(on_result)) {
  if (!detector_) throw std::invalid_argument("DetectorWorker: no detector");
  if (mode_ == Mode::kThreaded) thread_ = std::thread([this] { run(); });
}

DetectorWorker::~DetectorWorker() { close(); }

bool DetectorWorker::submit(std::int64_t stamp_ns, const cv::Mat& image) {
  // Copy outside the lock: the caller may reuse its buffer as soon as submit() returns.
  Frame frame{stamp_ns, image.clone()};
  {
    std::lock_guard lock(mutex_);
    if (closed_) return false;
    ++stats_.submitted;
    if (pending_) {
      ++stats_.replaced;
      result_ready_.notify_all();  // a waitFor() on the replaced stamp can give up now
    }
    pending_ = std::move(frame);
    if (mode_ == Mode::kThreaded) {
      frame_ready_.notify_one();
      return true;
    }
    frame = std::move(*pending_);
    pending_.reset();
    in_progress_ = frame.stamp_ns;
  }
  process(std::move(frame));
  return true;
}

void DetectorWorker::run() {
  for (;;) {
    Frame frame;
    {
      std::unique_lock lock(mutex_);
      frame_ready_.wait(lock, [this] { return closed_ || pending_.has_value(); });
      if (closed_) return;
      frame = std::move(*pending_);
      pending_.reset();
      in_progress_ = frame.stamp_ns;
    }
    process(std::move(frame));
  }
}

void DetectorWorker::process(Frame frame) {
  std::optional<DetectionResult> result;
  std::string error;
  try {
    result = detector_->detectAt(frame.stamp_ns, frame.image);
    result->stamp_ns = frame.stamp_ns;
  } catch (const std::exception& e) {
    error = e.what();
  }
  {
    std::lock_guard lock(mutex_);
    in_progress_.reset();
    if (result) {
      ++stats_.processed;
      latest_ = *result;
    } else {
      ++stats_.failed;
      last_error_ = error;
    }
  }
  result_ready_.notify_all();
  if (!result || !on_result_) return;
  try {
    on_result_(*result);
  } catch (const std::exception& e) {  // a throwing callback must not terminate the thread
    std::lock_guard lock(mutex_);
    last_error_ = std::string("result callback: ") + e.what();
  }
}

bool DetectorWorker::mayStillArrive(std::int64_t stamp_ns) const {
  return (pending_ && pending_->stamp_ns == stamp_ns) || (in_progress_ && *in_progress_ == stamp_ns);
}

std::optional<DetectionResult> DetectorWorker::waitFor(std::int64_t stamp_ns, double budget_ms) {
  const auto has_it = [&] { return latest_ && latest_->stamp_ns == stamp_ns; };
  std::unique_lock lock(mutex_);
  const auto budget = std::chrono::duration<double, std::milli>(budget_ms > 0.0 ? budget_ms : 0.0);
  result_ready_.wait_for(lock, budget, [&] { return has_it() || !mayStillArrive(stamp_ns); });
  if (has_it()) return latest_;
  return std::nullopt;
}

std::optional<DetectionResult> DetectorWorker::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

void DetectorWorker::close() {
  std::lock_guard serial(close_mutex_);
  {
    std::lock_guard lock(mutex_);
    if (!closed_) {
      closed_ = true;
      if (pending_) {
        ++stats_.discarded;
        pending_.reset();
      }
    }
  }
  frame_ready_.notify_all();
  result_ready_.notify_all();
  if (thread_.joinable()) thread_.join();
}

DetectorWorker::Stats DetectorWorker::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::string DetectorWorker::lastError() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

}  // namespace canyon::vision
