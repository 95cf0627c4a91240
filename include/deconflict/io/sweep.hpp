#pragma once
/// @file sweep.hpp
/// The sweep's files (docs/safety.md): one JSON line per encounter and strategy (encounters.jsonl), summary.json
/// and summary.md. Everything here is a pure function of the records in (index, strategy) order, so the bytes do
/// not depend on how the encounters were split across threads or ranks.

#include <deconflict/eval/sweep.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace deconflict::io {

/// summary.json's `integration`: the sweep's policy in words, with the lags when the model has them.
std::string integrationNote(const model::FixedWingLimits& limits);
/// summary.md's sentence on the world (sensing preset, wind) from summary.json; empty for the still, perfectly
/// seen world.
std::string worldNote(const nlohmann::ordered_json& summary);

/// The outcome's fields as a sweep line writes them (d_min_m ... elevation_effort_deg_s, in that order), appended to
/// `j`; `near_collision` is written only when given. summary.json's `flight` block is the same fields.
void appendOutcomeJson(nlohmann::ordered_json& j, const eval::Outcome& outcome, const sim::Scenario& scenario,
                       std::optional<bool> near_collision);

/// One record as the JSON object its line holds (the Python bindings take the records so, unprinted).
nlohmann::ordered_json encounterJson(const encounters::Encounter& encounter, const std::string& strategy,
                                     const eval::SweepRecord& record, double r_collision_fraction);
/// The JSON line of one record (no newline): encounterJson printed.
std::string encounterJsonLine(const encounters::Encounter& encounter, const std::string& strategy,
                              const eval::SweepRecord& record, double r_collision_fraction);

/// The JSON lines of one encounter's records, each with a trailing newline (an eval::EncounterText).
eval::EncounterText encounterJsonLines(const eval::SweepSpec& spec);

/// summary.json of a sweep from every record in (index, strategy) order. Fixed key order, doubles rounded to
/// 6 decimals: the same records give the same bytes (no thread count, rank count or clock in it).
nlohmann::ordered_json sweepSummaryJson(const eval::SweepSpec& spec, const std::vector<eval::SweepRecord>& records);
/// summary.md from the summary JSON.
std::string sweepSummaryMarkdown(const nlohmann::ordered_json& summary);

/// Writes out_dir/encounters.jsonl, out_dir/summary.json, out_dir/summary.md and out_dir/encounter_model.yaml (a
/// copy of the model file). Returns the summary.
nlohmann::ordered_json writeSweep(const eval::SweepSpec& spec, const std::vector<eval::SweepRecord>& records,
                                  const std::string& jsonl, const std::filesystem::path& out_dir);

}  // namespace deconflict::io
