#pragma once
/// @file flight.hpp
/// One scenario flown the way `run` flies it: with a strategy, and with `none` for the no-avoidance reference.
/// What a run directory holds (trace.csv, summary.json) is io's; this is the flying.

#include <deconflict/sim/engine.hpp>
#include <deconflict/sim/scenario.hpp>
#include <deconflict/sim/simulate.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <string>

namespace deconflict::eval {

/// A scenario flown with a strategy and with `none`.
struct ScenarioRun {
  std::string strategy;                    ///< its name
  strategies::Provenance provenance = strategies::Provenance::kPublished;
  strategies::ParameterList parameters;    ///< what it ran with (derived values resolved)
  sim::RunResult run;
  sim::RunResult no_avoidance;             ///< the same scenario flown with `none`
};

/// Flies `scenario` with `strategy` (trace rows to `sink`, which may be null; `extra` observers beside the run's own)
/// and with `none` (no trace), both under `policy`. Throws PreconditionError on an invalid scenario, and whatever the
/// strategy throws.
ScenarioRun flyScenario(const sim::Scenario& scenario, strategies::Strategy& strategy, sim::TraceSink* sink,
                        const sim::IntegrationPolicy& policy, std::span<sim::Observer* const> extra = {});
/// The same under the scenario's own integration (RK4 at dt_s, every step observed).
ScenarioRun flyScenario(const sim::Scenario& scenario, strategies::Strategy& strategy, sim::TraceSink* sink);

}  // namespace deconflict::eval
