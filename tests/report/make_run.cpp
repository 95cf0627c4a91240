// Test helper: flies a scenario into a run directory (trace.csv + summary.json) through the io layer, as
// `deconflict run SCENARIO --out DIR` does. Usage: report_make_run SCENARIO.yaml DIR [STRATEGY]
#include <deconflict/io.hpp>

#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: report_make_run SCENARIO.yaml DIR [STRATEGY]\n";
    return 2;
  }
  try {
    const auto loaded = deconflict::io::loadScenario(argv[1]);
    const std::string strategy = argc > 3 ? argv[3] : loaded.strategy;
    deconflict::io::runScenario(loaded, strategy.empty() ? "es" : strategy, argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "report_make_run: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
