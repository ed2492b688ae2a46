#include <CLI/CLI.hpp>

#include "apps/canyon/commands.h"

namespace canyon::app {
Command addEvalCommand(CLI::App& root) {
  CLI::App* c = root.add_subcommand("eval", "Evaluate a solution against truth");
  return {c, [] { return 1; }};
}
}  // namespace canyon::app
