// deconflict compare [--out DIR]: the paper's comparison (case 7, Tables 9-11, Table 12) run for real, on the same
// fixed-wing model (eval::runCompare); DIR/compare.json and DIR/compare.md (docs/comparison.md says how every
// figure is obtained).
#include "commands.hpp"

#include <deconflict/eval/compare.hpp>
#include <deconflict/io/compare.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/scenario.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace deconflict::app {
namespace {

struct CompareOptions {
  std::string out = "out/compare";
  std::string scenario;
  std::string bench;
  bool skip_cpu = false;
  bool force = false;
};

void compare(const CompareOptions& o, const std::string& command_line) {
  const auto start = std::chrono::steady_clock::now();
  io::guardOutputDirectory(o.out, io::toolIdentity("deconflict compare"), o.force);
  std::filesystem::path scenario = o.scenario;
  if (scenario.empty()) {
    const std::filesystem::path dir = io::findPaperScenarios();
    if (dir.empty())
      throw std::runtime_error("scenarios/paper not found above the current directory or the executable; pass --scenario");
    scenario = dir / "case7.yaml";
  }
  const io::LoadedScenario case7 = io::loadScenario(scenario);
  std::optional<eval::BenchmarkTimes> cpu;
  if (!o.skip_cpu) cpu = io::runDecisionBenchmarks(io::findBench(o.bench));
  const eval::CompareResult result = eval::runCompare(case7.scenario, cpu);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string md = io::writeCompare(io::compareJson(result, command_line, scenario.string(), wall), o.out);
  std::cout << md << "\nwrote " << o.out << "/compare.json and " << o.out << "/compare.md\n";
}

const CommandRegistrar reg{50, [](CLI::App& root) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* sub = root.add_subcommand(
      "compare", "Case 7, the speed grid (Tables 9-11) and CPU per decision (Table 12) for es, es-robust, fftc, dapf, orca, mvp, none");
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->add_option("--scenario", opts->scenario, "Case 7 scenario (default: scenarios/paper/case7.yaml)");
  sub->add_option("--bench", opts->bench, "deconflict_bench executable (default: next to this one)");
  sub->add_flag("--no-cpu", opts->skip_cpu, "Skip the CPU benchmarks (Table 12)");
  sub->add_flag("--force", opts->force, "Write into DIR even if it holds another command's outputs");
  sub->footer("Example: deconflict compare --out build/compare");
  sub->callback([opts, sub] {
    std::string cmd = "deconflict compare";
    if (sub->count("--out") > 0) cmd += " --out " + opts->out;
    if (!opts->scenario.empty()) cmd += " --scenario " + opts->scenario;
    if (!opts->bench.empty()) cmd += " --bench " + opts->bench;
    if (opts->skip_cpu) cmd += " --no-cpu";
    compare(*opts, cmd);
  });
}};

}  // namespace
}  // namespace deconflict::app
