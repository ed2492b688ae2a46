#include "solution/writers.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/diagnostics.h"
#include "solution/writer_impl.h"

namespace canyon {
namespace {

// Owns the file so that the format writers only ever see a stream. The stream is declared first
// so that it outlives the writer that refers to it.
class FileSolutionWriter : public SolutionWriter {
 public:
  FileSolutionWriter(std::string path, std::unique_ptr<std::ofstream> file)
      : path_(std::move(path)), file_(std::move(file)) {}
  void setInner(std::unique_ptr<SolutionWriter> inner) { inner_ = std::move(inner); }
  void write(const SolutionEpoch& e) override { inner_->write(e); }
  void finish() override {
    inner_->finish();
    file_->flush();
    if (!*file_) throw std::runtime_error(fmt::format("{}: write failed", path_));
  }

 private:
  std::string path_;
  std::unique_ptr<std::ofstream> file_;
  std::unique_ptr<SolutionWriter> inner_;
};

}  // namespace

std::optional<SolutionFormat> formatForPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pos") return SolutionFormat::Pos;
  if (ext == ".csv") return SolutionFormat::Csv;
  if (ext == ".nmea") return SolutionFormat::Nmea;
  if (ext == ".tum") return SolutionFormat::Tum;
  return std::nullopt;
}

std::unique_ptr<SolutionWriter> makeSolutionWriter(std::ostream& out, SolutionFormat f, const SolutionInfo& info) {
  switch (f) {
    case SolutionFormat::Pos: return detail::makePosWriter(out, info);
    case SolutionFormat::Csv: return detail::makeCsvWriter(out, info);
    case SolutionFormat::Nmea: return detail::makeNmeaWriter(out, info);
    case SolutionFormat::Tum: return detail::makeTumWriter(out, info);
  }
  throw UsageError("unknown solution format");
}

std::unique_ptr<SolutionWriter> makeSolutionWriter(const std::string& path, const SolutionInfo& info) {
  const auto f = formatForPath(path);
  if (!f) throw UsageError(fmt::format("{}: unknown output format (use .pos, .csv, .nmea or .tum)", path));
  // Binary mode: NMEA needs exact CRLF, and the other formats exact LF, on every platform.
  auto file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
  if (!*file) throw std::runtime_error(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  std::ostream& os = *file;
  auto w = std::make_unique<FileSolutionWriter>(path, std::move(file));
  w->setInner(makeSolutionWriter(os, *f, info));
  return w;
}

}  // namespace canyon
