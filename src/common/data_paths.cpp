#include "common/data_paths.h"

#include <cstdlib>

namespace canyon {
namespace {
std::optional<std::filesystem::path> resolve(const char* env, const char* sub,
                                             const std::filesystem::path& source_dir) {
  std::filesystem::path p;
  if (const char* v = std::getenv(env); v && *v) p = v;
  else if (!source_dir.empty()) p = source_dir / ".." / "shared" / sub;
  else p = std::filesystem::path("..") / "shared" / sub;
  std::error_code ec;
  if (!std::filesystem::is_directory(p, ec)) return std::nullopt;
  return std::filesystem::weakly_canonical(p, ec);
}
}  // namespace

std::optional<std::filesystem::path> dataRoot(const std::filesystem::path& source_dir) {
  return resolve("CANYON_DATA", "data", source_dir);
}
std::optional<std::filesystem::path> modelsRoot(const std::filesystem::path& source_dir) {
  return resolve("CANYON_MODELS", "models", source_dir);
}

}  // namespace canyon
