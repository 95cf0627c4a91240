// A sweep's encounter flown again as the sweep flew it (include/deconflict/io/sweep_replay.hpp).
#include <deconflict/io/sweep_replay.hpp>

#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace deconflict::io {

eval::SweepSpec sweepSpecOfDirectory(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "summary.json";
  std::ifstream f(file);
  if (!f) throw std::runtime_error("cannot open " + file.string() + " (is it a sweep output directory?)");
  const nlohmann::ordered_json s = nlohmann::ordered_json::parse(f, nullptr, false);
  if (!s.is_object() || s.value("tool", std::string()) != "deconflict sweep")
    throw std::runtime_error(file.string() + " is not a sweep's summary");
  eval::SweepSpec spec;
  try {
    spec.model_file = s.at("model_file").get<std::string>();
    spec.seed = s.at("seed").get<std::uint64_t>();
    spec.encounters = s.at("encounters").get<std::uint64_t>();
    spec.strategies = s.at("strategies").get<std::vector<std::string>>();
    spec.right_of_way = s.value("right_of_way", std::string());
    // The parameters flown (the model's with --strategy-param's over them) over the model's again: the same.
    if (s.contains("strategy_params")) spec.strategy_params = strategyParamsOfJson(s["strategy_params"], file.string() + ": strategy_params");
    parseEquipage(s.value("equipage", std::string("own")), spec, file.string() + ": equipage");
    spec.model = loadEncounterModel(dir / "encounter_model.yaml");
    // A sweep run with --sensing flew the model with that preset in place of its own sensing block.
    if (s.contains("sensing") && s["sensing"].value("source", std::string("model")) == "--sensing") {
      spec.sensing_override = s["sensing"].at("preset").get<std::string>();
      spec.model.sensing = sensingPresetOrThrow(spec.sensing_override);
      spec.model.validate();
    }
  } catch (const nlohmann::ordered_json::exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  return spec;
}

std::string sweepLineOf(const std::filesystem::path& dir, std::uint64_t index, const std::string& strategy) {
  std::ifstream f(dir / "encounters.jsonl");
  std::string line;
  const std::string prefix = "{\"index\":" + std::to_string(index) + ",\"strategy\":\"" + strategy + "\"";
  while (std::getline(f, line))
    if (line.compare(0, prefix.size(), prefix) == 0) return line;
  return {};
}

SweepLineReplay replaySweepLine(const std::filesystem::path& dir, std::uint64_t index, const std::string& strategy) {
  const eval::SweepSpec spec = sweepSpecOfDirectory(dir);
  const auto k = std::find(spec.strategies.begin(), spec.strategies.end(), strategy);
  SweepLineReplay r;
  if (k == spec.strategies.end()) return r;
  r.record = eval::sweepRecord(spec, index, static_cast<std::size_t>(k - spec.strategies.begin()), &r.encounter);
  r.flown = sweepLineJson(spec, r.encounter, r.record).dump();
  r.recorded = sweepLineOf(dir, index, strategy);
  return r;
}

}  // namespace deconflict::io
