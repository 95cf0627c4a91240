#pragma once
/// @file registry.hpp
/// Every strategy by name: `es`, `es-robust`, `fftc`, `dapf`, `orca`, `mvp`, `none`, `clairvoyant`.

#include <deconflict/sim/scenario.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <cstddef>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace deconflict::strategies {

/// Names accepted by makeStrategy, in display order.
std::vector<std::string_view> strategyNames();

/// The context a strategy flying `scenario` is built from (its plan, parameters, limits, intruder count and, for
/// the clairvoyant bound, the intruders' true motion and the run's duration).
StrategyContext contextFor(const sim::Scenario& scenario);

/// How many intruders the strategy of an aircraft that is shown at most `neighbours` at a time (sim::Traffic's
/// max_neighbours) must be built for: a tracker keeps a silent track for `drop_after_s` (es-robust's
/// tracker_drop_after_s, by default five of the sensor's update periods: EsRobustParams::fromContext), so it may hold
/// the neighbours of ceil(drop_after_s / t_sam) + 1 decisions at once; never more than `others`, the other aircraft
/// of the flight (each has one id, so one track), however long the drop time.
std::size_t tracksForNeighbours(std::size_t neighbours, double t_sam_s, double drop_after_s,
                                std::size_t others = std::numeric_limits<std::size_t>::max());

/// The context of one equipped aircraft of a scenario's `aircraft:` list: its own plan and limits, the scenario's
/// guidance, parameters, sensing and wind estimate, and room for `max_intruders` intruders. No intruder truth: the
/// clairvoyant bound cannot fly several equipped aircraft (makeStrategies refuses it).
StrategyContext contextForAircraft(const sim::Scenario& scenario, const sim::AircraftSpec& aircraft,
                                   std::size_t max_intruders, int aircraft_number = 0);

/// One strategy instance per equipped aircraft of the scenario, in the order of its `aircraft:` list (its own
/// `strategy`, else `default_name`). For an `ownship:` + `intruders:` scenario, one: makeStrategy(default_name,
/// scenario). Throws std::invalid_argument on an unknown name, and for `clairvoyant` with more than one equipped
/// aircraft (it needs every aircraft's future, which equipped aircraft choose as they fly).
std::vector<std::unique_ptr<Strategy>> makeStrategies(const sim::Scenario& scenario, std::string_view default_name);

/// Builds a strategy by name. Throws std::invalid_argument naming the unknown name and the known ones, or a bad
/// parameter override.
std::unique_ptr<Strategy> makeStrategy(std::string_view name, const StrategyContext& context);
/// makeStrategy(name, contextFor(scenario)).
std::unique_ptr<Strategy> makeStrategy(std::string_view name, const sim::Scenario& scenario);

}  // namespace deconflict::strategies
