#pragma once
/// @file registry.hpp
/// Every strategy by name: `es`, `es-robust`, `fftc`, `dapf`, `orca`, `mvp`, `none`, `clairvoyant`.

#include <deconflict/sim/scenario.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <memory>
#include <string_view>
#include <vector>

namespace deconflict::strategies {

/// Names accepted by makeStrategy, in display order.
std::vector<std::string_view> strategyNames();

/// The context a strategy flying `scenario` is built from (its plan, parameters, limits, intruder count and, for
/// the clairvoyant bound, the intruders' true motion and the run's duration).
StrategyContext contextFor(const sim::Scenario& scenario);

/// Builds a strategy by name. Throws std::invalid_argument naming the unknown name and the known ones, or a bad
/// parameter override.
std::unique_ptr<Strategy> makeStrategy(std::string_view name, const StrategyContext& context);
/// makeStrategy(name, contextFor(scenario)).
std::unique_ptr<Strategy> makeStrategy(std::string_view name, const sim::Scenario& scenario);

}  // namespace deconflict::strategies
