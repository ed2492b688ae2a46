#pragma once
// Progress on long runs: a single updating line on stderr, only when stderr is a terminal
// (so logs and pipes stay clean).
#include <chrono>
#include <cstddef>
#include <string>

namespace canyon {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void update(std::size_t done);  ///< cheap; redraws at most ~10 times a second
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace canyon
