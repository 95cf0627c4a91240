#pragma once
// Subcommands register themselves here, so main() stays thin and each command lives in its own file.
#include <CLI/CLI.hpp>

#include <functional>

namespace deconflict::app {

using AddCommand = std::function<void(CLI::App& root)>;

/// Called from a static object in each command's file; `order` fixes the order in --help.
struct CommandRegistrar {
  CommandRegistrar(int order, AddCommand add);
};

/// Adds every registered command to `root` in order.
void addRegisteredCommands(CLI::App& root);

}  // namespace deconflict::app
