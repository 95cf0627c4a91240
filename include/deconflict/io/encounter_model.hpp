#pragma once
/// @file encounter_model.hpp
/// The encounter-model YAML of the sweep, and an encounter as a scenario YAML (for `run` and `replay`)
/// (docs/encounters.md).

#include <deconflict/encounters/generator.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace deconflict::io {

/// Parses and validates an encounter-model file. Every key is optional (the defaults of EncounterModel) and must be
/// known; a range is a number or [lo, hi]. Throws ScenarioError naming the file, line and key.
encounters::EncounterModel loadEncounterModel(const std::filesystem::path& path);

/// The model as JSON (degrees where the file has them), for summaries.
nlohmann::ordered_json encounterModelJson(const encounters::EncounterModel& model);

/// The encounter as a scenario YAML that loadScenario reads back into the same sim::Scenario, bit for bit
/// (doubles are written shortest-round-trip).
std::string encounterScenarioYaml(const encounters::Encounter& encounter, const std::string& strategy);

}  // namespace deconflict::io
