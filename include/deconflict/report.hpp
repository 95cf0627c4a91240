#pragma once
/// @file report.hpp
/// Self-contained interactive HTML reports of saved runs (trace.csv + summary.json in a run directory).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace deconflict::report {

struct ReportOptions {
  std::string title = "deconflict report";
  std::size_t max_points_per_trace = 3000;  ///< traces are decimated for plotting; the CSV keeps everything
  std::filesystem::path paper_json;         ///< optional: a paper.json whose table is shown first
};

/// Builds one HTML file (Plotly inlined, opens offline) from one or more run directories. Runs of the same
/// scenario overlay; runs of different scenarios get their own sections. Throws std::runtime_error naming the
/// file when a run directory is unreadable.
void writeReport(const std::vector<std::filesystem::path>& run_dirs, const std::filesystem::path& out_html,
                 const ReportOptions& options = {});

}  // namespace deconflict::report
