#pragma once
// Subcommands register themselves here, so main() stays thin and each command lives in its own file.
#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace deconflict::app {

using AddCommand = std::function<void(CLI::App& root)>;

/// Called from a static object in each command's file; `order` fixes the order in --help.
struct CommandRegistrar {
  CommandRegistrar(int order, AddCommand add);
};

/// Thrown by a command to end the program with `status` after main() prints "deconflict: <message>" on stderr: an
/// interrupted sweep exits 130 after SIGINT and 143 after SIGTERM (128 + the signal, as a shell reports a process
/// those signals end), so that a script tells an interruption from a failure (status 1).
struct ExitStatus : std::runtime_error {
  ExitStatus(int code, const std::string& message) : std::runtime_error(message), status(code) {}
  int status;
};

/// Adds every registered command to `root` in order.
void addRegisteredCommands(CLI::App& root);

}  // namespace deconflict::app
