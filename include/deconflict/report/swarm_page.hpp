#pragma once
/// @file swarm_page.hpp
/// The page of swarm runs (docs/swarm.md section 7): self-contained HTML like the run report. Of the first run given,
/// an animation of every traced aircraft with a time slider (positions coloured by phase, the safety sphere's outline
/// about every aircraft in conflict, losses marked where they happened), losses per flight hour as the run went on,
/// and the arrivals (arrived or not, finish times against the straight-line time). Of every run given, a table; and
/// when runs of a `flows` workload at two densities or more are among them, losses per flight hour against density,
/// one line per strategy, with the density above which losses begin. Decimated so that a 10,000-aircraft run stays a
/// page of a few megabytes: at most kMaxFramePoints aircraft-frames are drawn (fewer frames for more aircraft, every
/// k-th aircraft beyond kMaxFramePoints / kMinFrames of them).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace deconflict::report {

/// Aircraft-frames drawn at most, and the fewest frames before aircraft are thinned.
inline constexpr std::size_t kMaxFramePoints = 500000;
inline constexpr std::size_t kMinFrames = 24;

/// The directories a swarm page shows: `dirs` when each is a traffic run (`swarm`, or `run` of several equipped
/// aircraft); a single directory that is not a run, the traffic runs among its subdirectories (a study: e.g. one
/// `swarm flows` per density and strategy), by name. Empty when neither.
std::vector<std::filesystem::path> swarmRunDirs(const std::vector<std::filesystem::path>& dirs);

/// The page's data (what web/swarm.js draws). Throws std::runtime_error naming the file (and line) when a run's
/// summary.json, pairs.csv, arrivals.csv or trace.csv is missing or malformed.
nlohmann::json swarmPageData(const std::vector<std::filesystem::path>& run_dirs);

/// Writes the page; the title defaults to the first run's. Throws as swarmPageData, and when this build has no
/// Plotly to embed.
void writeSwarmReport(const std::vector<std::filesystem::path>& run_dirs, const std::filesystem::path& out_html,
                      const std::string& title = "");

}  // namespace deconflict::report
