#pragma once
// Exit codes of the command-line contract (docs/cli.md).
namespace canyon::app {
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitBadInput = 3;
}  // namespace canyon::app
