#pragma once
/// @file sweep_replay.hpp
/// One encounter of a sweep's output directory flown again as the sweep flew it (`deconflict replay`): the spec is
/// read back from the directory (summary.json's seed, strategies, equipage, right of way and sensing preset;
/// encounter_model.yaml), the encounter flown with the one strategy through eval::sweepRecord (the sweep's own
/// flight: the ownship alone, or every aircraft equipped under `--equipage all`), and its line printed by
/// io::sweepLineJson, the lines' one source, so that it is the sweep's line byte for byte when the flight is.

#include <deconflict/eval/sweep.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace deconflict::io {

/// The sweep spec of a sweep's directory (its encounters the sweep's count). Throws std::runtime_error when
/// summary.json is missing or not a sweep's, std::invalid_argument on a bad field in it (named), ScenarioError on a
/// bad encounter_model.yaml.
eval::SweepSpec sweepSpecOfDirectory(const std::filesystem::path& dir);

/// The line of (index, strategy) in the directory's encounters.jsonl, without its newline; empty when absent.
std::string sweepLineOf(const std::filesystem::path& dir, std::uint64_t index, const std::string& strategy);

struct SweepLineReplay {
  encounters::Encounter encounter;
  eval::SweepRecord record;
  std::string flown;     ///< the line of the record flown again; empty when not one of the sweep's strategies
  std::string recorded;  ///< the sweep's line of it; empty when the directory holds none
  bool reproduced() const noexcept { return !recorded.empty() && flown == recorded; }
};

/// Encounter `index` of the sweep in `dir` flown again with `strategy` as the sweep flew it; nothing flown (both
/// lines empty) when the sweep did not fly that strategy.
SweepLineReplay replaySweepLine(const std::filesystem::path& dir, std::uint64_t index, const std::string& strategy);

}  // namespace deconflict::io
