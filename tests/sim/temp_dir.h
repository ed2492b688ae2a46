#pragma once
// A fresh folder under the system temp dir for one simulator test, removed again at its end.
#include <filesystem>
#include <string>
#include <system_error>

namespace canyon::sim::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("canyon_sim_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  operator const std::filesystem::path&() const { return path; }
  std::filesystem::path operator/(const std::string& s) const { return path / s; }
  std::string string() const { return path.string(); }
};

}  // namespace canyon::sim::test
