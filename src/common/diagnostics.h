#pragma once
// How readers report damaged input (see docs/cli.md, "Exit codes and messages"):
//  - an unusable file throws InputError (the CLI maps it to exit 3), naming file, line, reason;
//  - a damaged but skippable part (one epoch, one record) is a Warning collected in Diagnostics,
//    and reading goes on; with strict mode the first warning becomes an InputError instead.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace canyon {

/// Unusable input. what() is "FILE:LINE: REASON" (LINE omitted when 0).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, std::string reason);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

/// Bad configuration or command-line usage (exit 2 in the CLI).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Warning {
  std::string file;
  std::size_t line = 0;
  std::string reason;
  std::string toString() const;
};

/// Collects warnings about damaged input. Not thread-safe: one per reading thread.
class Diagnostics {
 public:
  explicit Diagnostics(bool strict = false) : strict_(strict) {}

  /// Records a warning; in strict mode throws InputError instead.
  void warn(const std::string& file, std::size_t line, const std::string& reason);

  /// Called for each warning as it is recorded (e.g. to print it at once).
  void setSink(std::function<void(const Warning&)> sink) { sink_ = std::move(sink); }

  bool strict() const { return strict_; }
  const std::vector<Warning>& warnings() const { return warnings_; }
  std::size_t count() const { return warnings_.size() + dropped_; }

 private:
  bool strict_;
  std::vector<Warning> warnings_;
  std::size_t dropped_ = 0;  // beyond kMaxStored, counted but not stored
  std::function<void(const Warning&)> sink_;
  static constexpr std::size_t kMaxStored = 10000;
};

}  // namespace canyon
