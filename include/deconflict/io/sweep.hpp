#pragma once
/// @file sweep.hpp
/// The sweep's files (docs/safety.md): one JSON line per encounter and strategy (encounters.jsonl), summary.json
/// and summary.md. Everything here is a pure function of the records in (index, strategy) order, so the bytes do
/// not depend on how the encounters were split across threads or ranks.

#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/sweep_summary.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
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

/// One record as its line of the sweep `spec` holds it: encounterJson, with the equipped pairs (and `own`) of an
/// `--equipage all` sweep (the Python bindings take the records so).
nlohmann::ordered_json sweepLineJson(const eval::SweepSpec& spec, const encounters::Encounter& encounter,
                                     const eval::SweepRecord& record);

/// The JSON lines of one encounter's records, each with a trailing newline (an eval::EncounterText).
eval::EncounterText encounterJsonLines(const eval::SweepSpec& spec);

/// summary.json of a sweep from every record in (index, strategy) order. Fixed key order, doubles rounded to
/// 6 decimals: the same records give the same bytes (no thread count, rank count or clock in it).
/// The depth figure's name: d_min_over_r_safe for the sphere (every existing sweep's key), well_clear_ratio for the
/// other volumes (core::WellClearVolume::ratio).
std::string depthFigureKey(core::VolumeKind volume);
/// What a loss and a near collision are under the model's volume, as the sweep's and degrade's JSON say it:
/// `r_collision`, and with a volume other than the sphere `loss_of_separation_definition`.
void appendVolumeDefinitions(nlohmann::ordered_json& j, const encounters::EncounterModel& model);

nlohmann::ordered_json sweepSummaryJson(const eval::SweepSpec& spec, const std::vector<eval::SweepRecord>& records);
/// The paired comparison with `none` as summary.json and degrade.json write it, appended to `j`:
/// induced_loss_of_separation, resolved_loss_of_separation, risk_ratio {value, ci95, lost_by_both} and
/// closer_than_none; each null when `none` was not flown.
void appendVersusNoneJson(nlohmann::ordered_json& j, const std::optional<eval::VersusNone>& versus_none);
/// A table cell of a paired rate of `holder` (a strategy of summary.json, a result of degrade.json): "count (rate %
/// [lo, hi])", "-" when null.
std::string versusNoneCell(const nlohmann::ordered_json& holder, const char* key);
/// A table cell of `holder`'s risk_ratio: "value [lo, hi]", the value alone without an interval, "-" without a ratio.
std::string riskRatioCell(const nlohmann::ordered_json& holder);
/// summary.md from the summary JSON.
std::string sweepSummaryMarkdown(const nlohmann::ordered_json& summary);

/// `sweep --equipage` as the command line spells it: "own", "all" or "own,all".
std::string equipageText(const eval::SweepSpec& spec);
/// Sets spec.equipage and spec.with_own from "own", "all", "own,all" (or "all,own"); throws std::invalid_argument
/// "OPTION: 'TEXT' is not own, all or own,all".
void parseEquipage(const std::string& text, eval::SweepSpec& spec, const std::string& option);

/// The settings that decide a sweep's records, as summary.json and the checkpoint hold them: model_file, seed,
/// encounters, strategies. Every option that changes the records belongs here: `sweep --resume` compares the
/// command's options with it, and the directory guard (output_dir.hpp) tells one sweep from another by it.
nlohmann::ordered_json sweepSettingsJson(const eval::SweepSpec& spec);

/// What a sweep directory's checkpoint holds: the sweep's spec (its model read from the directory's
/// encounter_model.yaml), how many encounters are done and their records.
struct SweepCheckpoint {
  eval::SweepSpec spec;
  std::uint64_t done = 0;
  std::vector<eval::SweepRecord> records;
  std::uintmax_t jsonl_bytes = 0;    ///< encounters.jsonl's size with exactly the done encounters
  std::uintmax_t records_bytes = 0;  ///< checkpoint/records.bin's
};

/// A sweep's output directory, written as the sweep goes (docs/encounters.md, "Interruption and resume"): the
/// lines of each block of encounters are appended to encounters.jsonl as it is done, their records to
/// checkpoint/records.bin, and then checkpoint/state.json says how far both go. A sweep stopped at any point
/// therefore leaves complete lines in index order; a kill between two writes leaves files longer than the
/// checkpoint says, and resume cuts them back. summary.json and summary.md are written by writeSummary(): of what
/// is done, marked "complete": false until every encounter is; the checkpoint is removed once it is.
class SweepDirectory {
 public:
  /// Starts the sweep's files in `dir` (created if need be): encounter_model.yaml (a copy of spec.model_file), an
  /// empty encounters.jsonl and a checkpoint with nothing done. Whether `dir` may be written is the caller's
  /// question (guardOutputDirectory).
  static SweepDirectory create(const eval::SweepSpec& spec, const std::filesystem::path& dir);
  /// Reads the checkpoint of the interrupted sweep in `dir`, changing nothing. Throws std::runtime_error naming the
  /// directory when it holds no interrupted sweep (none at all, or a complete one).
  static SweepCheckpoint read(const std::filesystem::path& dir);
  /// Opens the interrupted sweep in `dir` to go on with it: read(), then encounters.jsonl and the records cut back
  /// to what the checkpoint says is done.
  static SweepDirectory resume(const std::filesystem::path& dir);

  const eval::SweepSpec& spec() const { return state_.spec; }
  /// Encounters [0, done()) are in the files.
  std::uint64_t done() const { return state_.done; }
  const std::vector<eval::SweepRecord>& records() const { return state_.records; }

  /// Appends encounters [done(), to): their lines (text, in index order) and records, then the checkpoint.
  void append(std::uint64_t to, std::span<const eval::SweepRecord> records, const std::string& text);
  /// Writes summary.json and summary.md of the encounters done, and removes the checkpoint when all are. Returns
  /// the summary.
  nlohmann::ordered_json writeSummary();

 private:
  SweepDirectory(std::filesystem::path dir, SweepCheckpoint state);
  void writeState() const;
  std::filesystem::path dir_;
  SweepCheckpoint state_;
};

/// The whole sweep at once, as SweepDirectory writes it: out_dir/encounters.jsonl, summary.json, summary.md and
/// encounter_model.yaml (a copy of the model file). Returns the summary.
nlohmann::ordered_json writeSweep(const eval::SweepSpec& spec, const std::vector<eval::SweepRecord>& records,
                                  const std::string& jsonl, const std::filesystem::path& out_dir);

/// The options of `deconflict sweep` that decide what it flies and where, as its command line spells them (with its
/// defaults), and which of them it gave: a resumed sweep flies with its directory's settings, and a given option
/// must agree with them.
struct SweepOptions {
  std::string model;  ///< encounter-model YAML; empty: scenarios/encounters/default.yaml (encounterModelFileOrDefault)
  std::uint64_t encounters = 1000;
  std::uint64_t seed = 1;
  std::string strategy = "es,none";  ///< comma-separated strategy names (empty ones are skipped)
  std::string sensing;               ///< a sensing preset replacing the model's; empty: the model's (and not given)
  std::string equipage = "own";      ///< who flies the strategies: own, all or own,all (eval::Equipage)
  std::string right_of_way;          ///< es and es-robust's right-of-way rule; empty: their default
  std::vector<std::string> strategy_params;  ///< `--strategy-param` texts, STRATEGY.KEY=VALUE (readStrategyParamOptions)
  std::string out = "out/sweep";     ///< a new sweep's directory
  std::string resume;                ///< the interrupted sweep's directory, to finish; empty: a new sweep into `out`
  bool force = false;                ///< a new sweep may write into a directory holding another run's outputs
  bool given_model = false, given_encounters = false, given_seed = false, given_strategy = false, given_out = false;
  bool given_equipage = false;
};

/// A comma-separated list of names as a command line gives it (`--strategy "es, none"`): each name trimmed of
/// spaces, empty ones skipped, then checked by checkNameList.
std::vector<std::string> nameList(const std::string& text, const std::string& option);
/// Refuses a list of strategy (or level) names that is empty or names one twice: throws std::invalid_argument
/// "OPTION: no name given" or "OPTION: NAME is named twice", with `option` as the user wrote it (`--strategy`, or
/// Python's `strategies`).
void checkNameList(const std::vector<std::string>& names, const std::string& option);

/// A sweep opened to fly: its spec, how far its directory already goes, and the directory when this process writes.
struct OpenedSweep {
  eval::SweepSpec spec;
  std::uint64_t done = 0;               ///< encounters [0, done) are in the directory (a resumed sweep's)
  std::optional<SweepDirectory> files;  ///< set when opened with `write`
};

/// Opens the sweep the options ask for. Every process of a sweep opens it (they fly with the same spec); one, with
/// `write`, also opens its directory.
/// - options.resume set: the interrupted sweep there (SweepDirectory::read, and with `write` resume). Throws
///   std::runtime_error "sweep --resume DIR: OPTION VALUE disagrees with the sweep's RECORDED (options may be left
///   out: the directory has them)" for the first given option that disagrees with the directory, in the order
///   --encounters, --seed, --strategy, --model, --sensing, --equipage, --right-of-way, --strategy-param, --out:
///   strategies compared as names, strategy parameters as values, models as their
///   settings, directories as canonical paths.
/// - Else a new sweep: the model loaded, the sensing preset in place of its own, the strategy parameters read
///   (sweepStrategyParams), the spec checked
///   (eval::checkSweepSpec) before the directory is touched; with `write` the directory guarded
///   (guardOutputDirectory, options.force) and created. Throws std::runtime_error when no model is given and the
///   default one is not found.
OpenedSweep openSweep(const SweepOptions& options, bool write);

/// The `--strategy-param` texts of a sweep (`option` as the front end spells it) read and checked against the spec's
/// encounter 0 with its right-of-way rule (readStrategyParamOptions), for spec.strategy_params. Throws
/// std::invalid_argument as that does, and "OPTION S.right_of_way=V disagrees with RULE_OPTION R" when both set
/// a strategy's rule.
sim::StrategyParams sweepStrategyParams(const eval::SweepSpec& spec, std::span<const std::string> texts,
                                        const std::string& option, const std::string& right_of_way_option);

}  // namespace deconflict::io
