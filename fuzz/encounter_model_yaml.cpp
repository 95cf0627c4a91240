// Fuzz target: an encounter-model YAML file (io::loadEncounterModel) from arbitrary bytes. Properties: no crash or
// hang; a rejection is an io::ScenarioError reading "<file>:<line>: ..."; an accepted model generates encounters
// that are valid scenarios (sim::Scenario::validate) within the model's intruder count, whose first samples fly
// with es to a finite closest approach, and whose scenario YAML (replay's encounter.yaml) loads back.
#include "fuzz_support.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/strategies/registry.hpp>

#include <algorithm>
#include <cstring>
#include <string>

namespace {

using namespace deconflict;
using namespace deconflict::fuzz;

constexpr long kMaxSamples = 5;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return 0;
  static TempFile model_file("yaml");
  static TempFile scenario_file("scenario.yaml");
  const auto& path = model_file.write(data, size);
  encounters::EncounterModel model;
  try {
    model = io::loadEncounterModel(path);
  } catch (const io::ScenarioError& e) {
    requireFileLineError(e, path);
    return 0;
  }
  // Which encounter: from the input's bytes, so the fuzzer reaches different draws of the same model.
  std::uint64_t index = 0;
  std::memcpy(&index, data, std::min(size, sizeof index));
  encounters::Encounter e;
  try {
    e = encounters::generateEncounter(model, 1, index % 1000);
  } catch (const PreconditionError& x) {
    // A model whose constraints reject (almost) every draw: a configuration error, said as such, not a hang.
    require(std::string(x.what()).find("satisfies the model's constraints") != std::string::npos,
            "an accepted model generates encounters", x.what());
    return 0;
  }
  require(!e.scenario.intruders.empty() && e.scenario.intruders.size() <= model.intruder_count_weights.size(),
          "an encounter has 1 to count_weights.size() intruders", e.scenario.name);
  e.scenario.validate();  // throws (an uncaught exception: a crash) if the generator made an invalid scenario
  const std::string yaml = io::encounterScenarioYaml(e, "es");
  const auto& yaml_path = scenario_file.write(reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
  try {
    (void)io::loadScenario(yaml_path);
  } catch (const io::ScenarioError& x) {
    fail("an encounter's scenario YAML loads back", x.what());
  }

  sim::Scenario& s = e.scenario;
  s.duration_s = std::min(s.duration_s, static_cast<double>(kMaxSamples) * s.t_sam_s);
  const auto es = strategies::makeStrategy("es", s);
  const eval::Outcome o = eval::flyEncounter(s, *es);
  require(std::isfinite(o.d_min_m) && std::isfinite(o.t_d_min_s), "no non-finite number in any output", "d_min");
  return 0;
}
