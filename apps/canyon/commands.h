#pragma once
// Subcommands of the canyon executable. Each registers its options on a CLI11 app and returns a
// runner that executes after parsing; runners return an exit code and throw UsageError (exit 2)
// or InputError (exit 3) for bad usage or bad data.
#include <functional>

namespace CLI {
class App;
}

namespace canyon::app {

using Runner = std::function<int()>;

struct Command {
  CLI::App* app;
  Runner run;
};

Command addSolveCommand(CLI::App& root);
Command addEvalCommand(CLI::App& root);
Command addDemoCommand(CLI::App& root);
Command addSimulateCommand(CLI::App& root);

}  // namespace canyon::app
