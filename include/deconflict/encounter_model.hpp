#pragma once
/// @file encounter_model.hpp
/// The io side of Monte Carlo evaluation: the encounter-model YAML, an encounter as a scenario YAML (for `run` and
/// `replay`), and the sweep's records, JSON lines and summary (docs/encounters.md, docs/safety.md).

#include <deconflict/encounters.hpp>
#include <deconflict/io.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::io {

/// Parses and validates an encounter-model file. Every key is optional (the defaults of EncounterModel) and must be
/// known; a range is a number or [lo, hi]. Throws ScenarioError naming the file, line and key.
encounters::EncounterModel loadEncounterModel(const std::filesystem::path& path);

/// The model as JSON (degrees where the file has them), for summaries.
nlohmann::ordered_json encounterModelJson(const encounters::EncounterModel& model);

/// The encounter as a scenario YAML that loadScenario reads back into the same sim::Scenario, bit for bit
/// (doubles are written shortest-round-trip).
std::string encounterScenarioYaml(const encounters::Encounter& encounter, const std::string& strategy);

/// One encounter flown with one strategy: what the summary needs. Plain data.
struct SweepRecord {
  std::uint64_t index = 0;
  std::uint32_t strategy = 0;   ///< position in the sweep's strategy list
  std::uint32_t intruders = 0;
  std::array<std::uint8_t, encounters::kMaxIntruders> motion{};  ///< encounters::MotionType per intruder
  double r_safe_m = 0.0;
  encounters::Outcome outcome;
};

/// Builds the strategies of a sweep for one scenario (io::strategyContext, which carries the truth clairvoyant
/// reads). Throws std::invalid_argument on an unknown name.
std::unique_ptr<core::Strategy> makeSweepStrategy(const std::string& name, const sim::Scenario& scenario);

/// Generates encounter `index` and flies it with every strategy, appending one record and one JSON line (with a
/// trailing newline) per strategy.
void sweepEncounter(const encounters::EncounterModel& model, std::uint64_t seed, std::uint64_t index,
                    const std::vector<std::string>& strategies, std::vector<SweepRecord>& records, std::string& jsonl);

/// The outcome's fields as a sweep line writes them (d_min_m ... elevation_effort_deg_s, in that order), appended to
/// `j`; `near_collision` is written only when given. summary.json's `flight` block is the same fields.
void appendOutcomeJson(nlohmann::ordered_json& j, const encounters::Outcome& outcome, const sim::Scenario& scenario,
                       std::optional<bool> near_collision);

/// The JSON line of one record (no newline).
std::string encounterJsonLine(const encounters::Encounter& encounter, const std::string& strategy,
                              const SweepRecord& record, double r_collision_fraction);

struct SweepSpec {
  std::string model_file;  ///< as given (written into the summary)
  encounters::EncounterModel model;
  std::uint64_t seed = 0;
  std::uint64_t encounters = 0;
  std::vector<std::string> strategies;
};

/// 95 % Wilson score interval of k successes in n trials (z = 1.959963984540054). n = 0 gives [0, 1].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};
Interval wilsonInterval(std::uint64_t k, std::uint64_t n, double z = 1.959963984540054) noexcept;

/// summary.json of a sweep from every record in (index, strategy) order. Fixed key order, doubles rounded to
/// 6 decimals: the same records give the same bytes (no thread count, rank count or clock in it).
nlohmann::ordered_json sweepSummaryJson(const SweepSpec& spec, const std::vector<SweepRecord>& records);
/// summary.md from the summary JSON.
std::string sweepSummaryMarkdown(const nlohmann::ordered_json& summary);

}  // namespace deconflict::io
