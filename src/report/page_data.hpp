#pragma once
// What the page's script draws: one JSON document with every run, decimated for plotting, and the events found in
// the full-resolution trace. Private to the report library; exposed here for tests.

#include "trace.hpp"

#include <deconflict/report/report.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace deconflict::report {

/// Closest approach of the ownship to one intruder, over the full trace.
struct Approach {
  std::size_t intruder = 0;  ///< index into the intruders (track 1 is intruder 0)
  std::size_t index = 0;     ///< sample index of the minimum
  double distance_m = 0;
  double t_s = 0;
};

/// Distance from the ownship to every intruder at every ownship sample: the intruder rows' distance_m where the
/// trace has it, else computed from the positions; NaN where the intruder has no sample.
std::vector<std::vector<double>> intruderDistances(const Trace& trace);

/// The minimum of each intruder's distance series.
std::vector<Approach> closestApproaches(const Trace& trace, const std::vector<std::vector<double>>& distances);

/// Sample indices around every change of the ownship's phase: the sample before and the sample of the change.
std::vector<std::size_t> phaseChangeIndices(const Track& ownship);

/// The same for changes of recovery stage, mode or status that are not also phase changes.
std::vector<std::size_t> otherChangeIndices(const Track& ownship);

/// One run as the page's script reads it: decimated series, phase intervals, events, closest approaches and the
/// summary as read.
nlohmann::json runData(const Run& run, const ReportOptions& options);

/// The whole page's data: sections grouping runs of one scenario, in the order first seen.
nlohmann::json pageData(const std::vector<Run>& runs, const ReportOptions& options, const nlohmann::json& paper);

/// Fills the HTML template: title, CSS, Plotly, the data (escaped for a <script> element) and the page script.
std::string renderHtml(const nlohmann::json& data, const std::string& title);

}  // namespace deconflict::report
