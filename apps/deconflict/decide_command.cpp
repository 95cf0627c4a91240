// deconflict decide: the JSON-lines decision service (docs/design.md section 6.4). One stateless decision per line.
#include "commands.hpp"

#include <deconflict/io/decide.hpp>

#include <iostream>
#include <string>

namespace deconflict::app {
namespace {

void serve() {
  std::ios::sync_with_stdio(false);
  std::string line;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    const std::string answer = io::decideLine(line, number);
    if (answer.empty()) continue;  // blank line
    std::cout << answer << '\n' << std::flush;
  }
}

const CommandRegistrar reg{20, [](CLI::App& root) {
  CLI::App* sub = root.add_subcommand("decide", "Answer one ES decision per JSON line on stdin, on stdout");
  sub->footer(
      "Input line: {\"ownship\":{\"position_m\":[x,y,z],\"velocity_mps\":[vx,vy,vz]},\"intruders\":[{\"id\":\"b1\","
      "\"position_m\":[...],\"velocity_mps\":[...]}],\"params\":{\"r_safe_m\":556,\"c_r\":0.01,\"mode\":\"auto\","
      "\"climb_max_deg\":30,\"dive_max_deg\":30}}\n"
      "A bad line answers {\"error\":\"line N: <field>: <what>\"} and the service goes on.\n"
      "Example: echo '{\"ownship\":{\"position_m\":[0,0,0],\"velocity_mps\":[50,0,0]},\"intruders\":[{\"id\":\"b\","
      "\"position_m\":[3000,50,0],\"velocity_mps\":[-50,0,0]}]}' | deconflict decide");
  sub->callback([] { serve(); });
}};

}  // namespace
}  // namespace deconflict::app
