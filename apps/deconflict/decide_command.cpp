// deconflict decide: the JSON-lines decision services (docs/design.md section 6.4): one stateless ES decision per
// line, or a stateful es-robust session (--strategy es-robust).
#include "commands.hpp"

#include <deconflict/io/decide.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace deconflict::app {
namespace {

void serve(const std::string& strategy, bool bands) {
  std::ios::sync_with_stdio(false);
  std::optional<io::RobustDecideSession> session;
  if (strategy == "es-robust") session.emplace();
  std::string line;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    const std::string answer = session ? session->line(line, number) : io::decideLine(line, number, bands);
    std::cout << answer << '\n' << std::flush;
  }
}

const CommandRegistrar reg{20, [](CLI::App& root) {
  auto strategy = std::make_shared<std::string>("es");
  auto bands = std::make_shared<bool>(false);
  CLI::App* sub = root.add_subcommand("decide", "Answer one decision per JSON line on stdin, on stdout");
  sub->add_option("--strategy", *strategy,
                  "es: one stateless ES decision per line (default); es-robust: a stateful session, tracks kept "
                  "from line to line (each line needs t_s)")
      ->check(CLI::IsMember({"es", "es-robust"}))
      ->capture_default_str();
  sub->add_flag("--bands", *bands,
                "Also answer \"bands\" and \"kinematic_bands\": the conflict-free and conflicting ranges of track, "
                "horizontal speed, vertical speed and altitude with their regions (docs/design.md section 6.4)")
;
  sub->footer(
      "Input line: {\"ownship\":{\"position_m\":[x,y,z],\"velocity_mps\":[vx,vy,vz]},\"intruders\":[{\"id\":\"b1\","
      "\"position_m\":[...],\"velocity_mps\":[...]}],\"params\":{\"r_safe_m\":556,\"c_r\":0.01,\"mode\":\"auto\","
      "\"climb_max_deg\":30,\"dive_max_deg\":30}}\n"
      "Every line is answered: a bad one (a blank one too) with {\"error\":\"line N: <field>: <what>\"}, and the "
      "service goes on.\n"
      "Example: echo '{\"ownship\":{\"position_m\":[0,0,0],\"velocity_mps\":[50,0,0]},\"intruders\":[{\"id\":\"b\","
      "\"position_m\":[3000,50,0],\"velocity_mps\":[-50,0,0]}]}' | deconflict decide\n"
      "es-robust: the same line with \"t_s\":0 (then 1, 2, ...), optional \"plan\":{\"position_m\":[...],"
      "\"velocity_mps\":[...],\"heading_rate_rad_s\":0} (or heading_rate_deg_s) on the first line; see docs/design.md section 6.4.");
  sub->callback([strategy, bands] {
    if (*bands && *strategy != "es") throw std::runtime_error("--bands: only with --strategy es (a stateless line)");
    serve(*strategy, *bands);
  });
}};

}  // namespace
}  // namespace deconflict::app
