// deconflict report RUN_DIR [RUN_DIR...] -o FILE.html: one self-contained HTML report of saved runs; of a paper, a
// sweep or a degrade directory given alone, that directory's page (DIR/report.html unless -o says otherwise); of swarm
// runs (or a directory of them), the swarm page.
#include "commands.hpp"

#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/trace_reader.hpp>
#include <deconflict/report/report.hpp>
#include <deconflict/report/swarm_page.hpp>
#include <deconflict/report/sweep_page.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace deconflict::app {
namespace {

constexpr const char* kReportWants =
    "run directories (trace.csv and summary.json), or one paper, sweep or degrade directory alone";

struct ReportCommandOptions {
  std::vector<std::string> run_dirs;
  std::string out;
  std::string title;
  std::string paper_json;
  std::size_t max_points = report::ReportOptions{}.max_points_per_trace;
};

void writeReportCommand(ReportCommandOptions o) {
  using report::OutputKind;
  report::ReportOptions options;
  if (!o.title.empty()) options.title = o.title;
  options.max_points_per_trace = o.max_points;
  if (!o.paper_json.empty()) options.paper_json = o.paper_json;
  const OutputKind first = report::outputKindOf(o.run_dirs.front());
  if (o.out.empty()) {
    if (o.run_dirs.size() > 1)
      throw std::runtime_error("report: -o FILE.html is needed with several directories");
    o.out = (std::filesystem::path(o.run_dirs.front()) / "report.html").string();
  }
  // Swarm runs, or one directory holding them (a study), give the swarm page (report/swarm_page.hpp).
  const std::vector<std::filesystem::path> given(o.run_dirs.begin(), o.run_dirs.end());
  const std::vector<std::filesystem::path> swarms = report::swarmRunDirs(given);
  // A paper, sweep or degrade directory alone gives its own page; anything else must be run directories.
  if (!swarms.empty() && o.paper_json.empty()) {
    report::writeSwarmReport(swarms, o.out, o.title);
  } else if (o.run_dirs.size() == 1 && first == OutputKind::kPaper && o.paper_json.empty()) {
    report::writePaperReport(o.run_dirs.front(), o.out, options);
  } else if (o.run_dirs.size() == 1 && first == OutputKind::kSweep) {
    report::writeSweepReport(o.run_dirs.front(), o.out, o.title);
  } else if (o.run_dirs.size() == 1 && first == OutputKind::kDegrade) {
    report::writeDegradeDirectoryReport(o.run_dirs.front(), o.out, o.title);
  } else if (o.run_dirs.size() == 1 && first == OutputKind::kCompare) {
    // A compare directory (compare.json) gives the page `compare` writes beside it.
    const nlohmann::json compare = io::readJson(std::filesystem::path(o.run_dirs.front()) / "compare.json");
    if (o.title.empty()) report::writeCompareReport(compare, o.out);
    else report::writeCompareReport(compare, o.out, o.title);
  } else {
    // Anything but runs among several (or with --paper-json) is refused, saying what it is (io's one rule).
    for (const std::string& dir : o.run_dirs) {
      io::requireOutputsOf(dir, "deconflict run", "report", kReportWants);
      if (report::outputKindOf(dir) == OutputKind::kTraffic)
        throw std::runtime_error(dir + " holds a swarm run; report wants " + std::string(kReportWants) +
                                 " (swarm runs together, without run directories or --paper-json)");
    }
    std::vector<std::filesystem::path> dirs(o.run_dirs.begin(), o.run_dirs.end());
    report::writeReport(dirs, o.out, options);
  }
  std::printf("wrote %s\n", o.out.c_str());
}

const CommandRegistrar reg{40, [](CLI::App& root) {
  auto opts = std::make_shared<ReportCommandOptions>();
  CLI::App* sub = root.add_subcommand(
      "report", "Write one self-contained interactive HTML report (Plotly inlined, opens offline) of saved runs, a "
                "paper, a sweep or a degrade directory");
  sub->add_option("run_dirs", opts->run_dirs,
                  "Run directories (trace.csv + summary.json); runs of one scenario overlay. A single paper "
                  "directory (paper.json + caseN/) gives the report of every case; a single sweep directory "
                  "(summary.json + encounters.jsonl), degrade directory (degrade.json) or compare directory "
                  "(compare.json) its page. Swarm runs (deconflict swarm) give the swarm page, the first animated; "
                  "so does one directory whose subdirectories are swarm runs (a study: losses per flight hour "
                  "against density per strategy)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("-o,--out", opts->out, "Output HTML file (default with one directory: DIR/report.html)");
  sub->add_option("--title", opts->title, "Page title");
  sub->add_option("--paper-json", opts->paper_json, "A paper.json whose reproduction table is shown first")
      ->check(CLI::ExistingFile);
  sub->add_option("--max-points", opts->max_points, "Plotted samples per UAV and run (the CSV keeps all)")
      ->check(CLI::Range(std::size_t{2}, std::size_t{1000000}));
  sub->footer("Example: deconflict report out/case1 -o out/case1/report.html; deconflict report out/sweep (writes "
              "out/sweep/report.html); deconflict report out/flows-study (its swarm runs on one page)");
  sub->callback([opts] { writeReportCommand(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
