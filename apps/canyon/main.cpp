// canyon: GNSS RTK / INS / stereo-vision navigation for urban canyons. Command-line entry point;
// the contract (subcommands, flags, formats, exit codes) is in docs/cli.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "apps/canyon/commands.h"
#include "apps/canyon/exit_codes.h"
#include "common/diagnostics.h"

int main(int argc, char** argv) {
  using namespace canyon::app;
  CLI::App root{"canyon: tightly coupled GNSS RTK / INS / stereo-vision navigation for urban canyons"};
  root.require_subcommand(1);
  root.set_version_flag("--version", "canyon 0.1.0");
  const Command commands[] = {addSolveCommand(root), addEvalCommand(root), addDemoCommand(root),
                              addSimulateCommand(root)};
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = root.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    return kExitUsage;
  } catch (const canyon::UsageError& e) {
    std::fprintf(stderr, "canyon: error: %s\n", e.what());
    return kExitUsage;
  } catch (const canyon::InputError& e) {
    std::fprintf(stderr, "canyon: bad input: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canyon: failed: %s\n", e.what());
    return kExitFailure;
  }
}
