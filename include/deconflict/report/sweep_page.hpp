#pragma once
/// @file sweep_page.hpp
/// The pages of a sweep directory and of a degrade directory (docs/report.md): self-contained HTML like the run
/// report, drawn from the directory's files. The statistics are the sweep's summary.json (eval::summarizeSweep as
/// io renders it), never recomputed; the distributions (histograms, the scatter against `none`) are binned from
/// encounters.jsonl. And what kind of output directory a path is, so that every command can say what it was given
/// and what it wants (io::requireOutputsOf).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace deconflict::report {

/// What deconflict wrote into a directory, as io::outputIdentity reads it.
enum class OutputKind {
  kNone,     ///< none of the below
  kRun,      ///< `run` or `replay`: summary.json of a run (and trace.csv)
  kPaper,    ///< `paper`: paper.json and caseN/
  kSweep,    ///< `sweep`: summary.json of a sweep and encounters.jsonl (or an interrupted sweep's checkpoint)
  kDegrade,  ///< `degrade`: degrade.json
  kCompare,  ///< `compare`: compare.json
  kTraffic,  ///< `swarm`, or `run` of several equipped aircraft: summary.json of a traffic flight, pairs.csv, trace.csv
};
/// Throws std::runtime_error when a summary.json or checkpoint there cannot be read (io::outputIdentity).
OutputKind outputKindOf(const std::filesystem::path& dir);

/// The page of a sweep directory: its summary's rates with Wilson intervals (overall, by motion kind, by intruder
/// count, against `none`), d_min / r_safe histograms per strategy (log count axis, r_safe and near-collision lines),
/// manoeuvre-cost histograms, d_min against none's encounter by encounter, and the worst encounters with the
/// `replay` command of each (and a link to its report where `replay --report` wrote one in the sweep directory).
/// Throws std::runtime_error naming the file (and line) when the directory is not a readable sweep, and when this
/// build has no Plotly to embed.
void writeSweepReport(const std::filesystem::path& sweep_dir, const std::filesystem::path& out_html,
                      const std::string& title = "");

/// The page of a degrade directory's degrade.json (report::writeDegradeReport).
void writeDegradeDirectoryReport(const std::filesystem::path& degrade_dir, const std::filesystem::path& out_html,
                                 const std::string& title = "");

/// The page data of a sweep directory (what writeSweepReport embeds); exposed for tests. `out_html` decides the
/// links' relative paths.
nlohmann::json sweepPageData(const std::filesystem::path& sweep_dir, const std::filesystem::path& out_html);

}  // namespace deconflict::report
