#pragma once
/// @file strategy_params.hpp
/// Strategy parameters given on a command line (`--strategy-param STRATEGY.KEY=VALUE`, repeatable: sweep, degrade,
/// swarm, run) or by the Python bindings (`strategy_params={"es-robust": {...}}`), read as a scenario's or an
/// encounter model's `strategy_params:` block reads its values, and checked by the strategy they name before
/// anything is flown. Precedence (docs/design.md section 7): the command line's over the file's
/// (scenario or encounter model), the file's over each strategy's defaults.

#include <deconflict/sim/scenario.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace deconflict::io {

/// Reads each of `texts` as STRATEGY.KEY=VALUE (the key after the first '.', the value after the first '='; the
/// value a number, true / false, or a word such as right_of_way's rules-of-the-air, as in a file), then checks it by
/// building its strategy for `probe` with the entry over probe's own strategy_params, then all of them together.
/// Throws std::invalid_argument naming the option and the text as given: "OPTION TEXT: what" (no '=', no '.', an
/// empty name, key or value, a value that is none of those, a key given twice, an unknown strategy, a key the
/// strategy does not take with the keys it does, a value its rule refuses), and "OPTION: what" when the entries are
/// good one by one but not together.
sim::StrategyParams readStrategyParamOptions(std::span<const std::string> texts, const std::string& option,
                                             const sim::Scenario& probe);

/// Refuses a right_of_way in `params` other than `right_of_way` (the rule another option gave, when not empty): throws
/// std::invalid_argument "OPTION S.right_of_way=V disagrees with RULE_OPTION R".
void refuseRightOfWayConflict(const sim::StrategyParams& params, const std::string& right_of_way,
                              const std::string& option, const std::string& right_of_way_option);

/// What is wrong with strategy parameter `key` = `value` of `strategy`, built for `probe` with the entry over
/// probe's strategy_params (the strategy's rule, without the "strategy_params.NAME.KEY = " the strategy puts
/// before it); nullopt when it is taken. An unknown strategy is a problem of every key.
std::optional<std::string> strategyParamProblem(const std::string& strategy, const std::string& key,
                                                const sim::ParameterValue& value, const sim::Scenario& probe);

/// The parameters as JSON, strategy to key to value, every value exact (a double printed shortest round-trip, a
/// flag true / false, a word as a string): the sweep's settings and summaries, degrade.json.
nlohmann::ordered_json strategyParamsJson(const sim::StrategyParams& params);
/// strategyParamsJson read back (numbers as doubles). Throws std::invalid_argument naming `where` on anything else.
sim::StrategyParams strategyParamsOfJson(const nlohmann::ordered_json& j, const std::string& where);
/// The parameters as the `strategy_params:` block of a scenario YAML (nothing when empty), values exact: loading it
/// gives them back bit for bit.
std::string strategyParamsYaml(const sim::StrategyParams& params);
/// The parameters as a command line gives them: "es-robust.tube_sigma_scale=1.5 ..." (space-separated), for the
/// printed tables.
std::string strategyParamsText(const sim::StrategyParams& params);
/// The sentence of summary.md and degrade.md on a summary's `strategy_params` (" Strategy parameters over the
/// defaults: `...`."), empty without them.
std::string strategyParamsNote(const nlohmann::ordered_json& summary);

}  // namespace deconflict::io
