#pragma once
// Where shared test data and detector models live: $CANYON_DATA and $CANYON_MODELS, defaulting
// to ../shared/data and ../shared/models beside the source checkout. Never copied into the repo.
#include <filesystem>
#include <optional>

namespace canyon {

/// Root of the shared data, or nullopt if it does not exist.
std::optional<std::filesystem::path> dataRoot(const std::filesystem::path& source_dir = {});
std::optional<std::filesystem::path> modelsRoot(const std::filesystem::path& source_dir = {});

}  // namespace canyon
