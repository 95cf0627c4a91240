// deconflict: one CLI over the library. Each subcommand lives in its own *_command.cpp file.
#include "commands.hpp"
#include "version.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::app {
namespace {
std::vector<std::pair<int, AddCommand>>& registry() {
  static std::vector<std::pair<int, AddCommand>> commands;
  return commands;
}
}  // namespace

CommandRegistrar::CommandRegistrar(int order, AddCommand add) { registry().emplace_back(order, std::move(add)); }

void addRegisteredCommands(CLI::App& root) {
  auto& commands = registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, add] : commands) add(root);
}
}  // namespace deconflict::app

int main(int argc, char** argv) {
  CLI::App app{"deconflict: real-time 3-D collision avoidance for fixed-wing UAVs with unknown accelerations"};
  app.set_version_flag("--version", std::string("deconflict ") + deconflict::app::kVersion + " (commit " +
                                        deconflict::app::kCommit + ")");
  app.require_subcommand(1);
  deconflict::app::addRegisteredCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const deconflict::app::ExitStatus& e) {
    std::cerr << "deconflict: " << e.what() << '\n';
    return e.status;
  } catch (const std::exception& e) {
    std::cerr << "deconflict: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
