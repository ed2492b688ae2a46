#include "common/diagnostics.h"

#include <fmt/format.h>

namespace canyon {
namespace {
std::string location(const std::string& file, std::size_t line) {
  return line > 0 ? fmt::format("{}:{}", file, line) : file;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string reason)
    : std::runtime_error(fmt::format("{}: {}", location(file, line), reason)),
      file_(std::move(file)), line_(line), reason_(std::move(reason)) {}

std::string Warning::toString() const { return fmt::format("{}: {}", location(file, line), reason); }

void Diagnostics::warn(const std::string& file, std::size_t line, const std::string& reason) {
  if (strict_) throw InputError(file, line, reason + " (--strict)");
  Warning w{file, line, reason};
  if (sink_) sink_(w);
  if (warnings_.size() < kMaxStored) warnings_.push_back(std::move(w));
  else ++dropped_;
}

}  // namespace canyon
