#pragma once
/// @file summary.hpp
/// A run directory: trace.csv and summary.json (docs/design.md section 6.3) of one scenario flown by `run`.

#include <deconflict/eval/flight.hpp>
#include <deconflict/eval/track_log.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/sim/engine.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::io {

/// summary.json. Fixed key order; every double rounded to 6 decimals; null for what never happened (recovery never
/// started or completed, no intruder); last, the parameters the strategy ran with.
nlohmann::ordered_json summaryJson(const LoadedScenario& loaded, const eval::ScenarioRun& run);

/// tracks.json (es-robust only): per intruder, columns over the decisions of its estimated against its true turn
/// rate and acceleration, and the predicted tube at its closest approach against the truth (eval/track_log.hpp).
nlohmann::ordered_json tracksJson(const sim::Scenario& scenario, const std::vector<eval::IntruderTrackLog>& logs);

/// One scenario flown with a strategy and with `none`, as written to a run directory.
struct RunOutputs {
  eval::ScenarioRun flown;
  nlohmann::ordered_json summary;
};

/// Builds the strategy first (std::invalid_argument on an unknown name or parameter, before anything is written),
/// then creates `out_dir`, flies the scenario into out_dir/trace.csv (eval::flyScenario) and writes
/// out_dir/summary.json, and out_dir/tracks.json when the strategy is es-robust. `integration`: the engine's policy, by default the scenario's fixed step (RK4 at dt_s,
/// every step observed).
RunOutputs runScenario(const LoadedScenario& loaded, const std::string& strategy, const std::filesystem::path& out_dir,
                       std::optional<sim::IntegrationPolicy> integration = std::nullopt, bool write_bands = false);
/// `write_bands`: also out_dir/bands.csv (io/bands_csv.hpp; sim::BandsObserver with the scenario's alerting and
/// limits); without it a stale bands.csv of another run is removed.
/// The same with a strategy the caller built (one written in Python, through the bindings); the trace rows also go
/// to `also`, when given.
RunOutputs runScenario(const LoadedScenario& loaded, strategies::Strategy& strategy,
                       const std::filesystem::path& out_dir, std::optional<sim::IntegrationPolicy> integration,
                       sim::TraceSink* also = nullptr, bool write_bands = false);

}  // namespace deconflict::io
