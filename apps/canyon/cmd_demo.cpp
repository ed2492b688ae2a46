#include <CLI/CLI.hpp>

#include "apps/canyon/commands.h"

namespace canyon::app {
Command addDemoCommand(CLI::App& root) {
  CLI::App* c = root.add_subcommand("demo", "Run the built-in demonstration");
  return {c, [] { return 1; }};
}
}  // namespace canyon::app
