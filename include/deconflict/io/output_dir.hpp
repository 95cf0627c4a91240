#pragma once
/// @file output_dir.hpp
/// Which run a directory's outputs belong to, and the guard that keeps one run from overwriting another's
/// directory (docs/design.md section 7).
///
/// The rule: a command may write into a directory that does not exist, that holds none of the files by which a
/// run is known (summary.json, a sweep's checkpoint/state.json, paper.json, compare.json), or whose files say they
/// are the outputs of the same run: `run` and `replay` the same scenario name flown with the same strategy, `sweep`
/// the same model file, seed, number of encounters and strategies, `paper` and `compare` any earlier output of the
/// same command. Anything else (another run, or such a file that cannot be read) is refused unless forced.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace deconflict::io {

/// The identity of a run of `run` or `replay`: {"tool": "deconflict run", "scenario", "strategy"}.
nlohmann::ordered_json runIdentity(const std::string& scenario, const std::string& strategy);
/// The identity of a sweep: {"tool": "deconflict sweep", "model_file", "seed", "encounters", "strategies"}, the
/// settings that decide its records (io::sweepSettingsJson).
nlohmann::ordered_json sweepIdentity(const nlohmann::ordered_json& settings);
/// The identity of the outputs of a command without settings of its own (`paper`, `compare`): {"tool": tool}.
nlohmann::ordered_json toolIdentity(const std::string& tool);

/// The identity of what `dir` holds, read from its files; null when it holds none of them (or does not exist).
/// Throws std::runtime_error when such a file exists but says nothing this code recognises.
nlohmann::ordered_json outputIdentity(const std::filesystem::path& dir);

/// Throws std::runtime_error naming the directory, what it holds and `--force` unless `dir` may take the outputs
/// of `identity` (the rule above). With `force` it never throws.
void guardOutputDirectory(const std::filesystem::path& dir, const nlohmann::ordered_json& identity, bool force);

}  // namespace deconflict::io
