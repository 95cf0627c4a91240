// Strategy parameters from a command line or the bindings, and their checks shared with the files' blocks
// (include/deconflict/io/strategy_params.hpp).
#include <deconflict/io/strategy_params.hpp>

#include <deconflict/eval/sweep.hpp>
#include <deconflict/strategies/registry.hpp>

#include "yaml_reader.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <variant>

namespace deconflict::io {

namespace {

using ojson = nlohmann::ordered_json;

// The strategies' messages name the parameter themselves ("strategy_params.NAME.KEY = VALUE RULE", or
// "strategy_params.NAME: ..." for an unknown key or a rule over several): the callers name it already.
std::string withoutPrefix(const std::string& what, const std::string& strategy, const std::string& key) {
  const std::string block = "strategy_params." + strategy;
  for (const std::string& prefix : {block + "." + key + " = ", block + ": "})
    if (what.compare(0, prefix.size(), prefix) == 0) return what.substr(prefix.size());
  return what;
}

// Every strategy named in `params`, built for `probe` with them over probe's own: the first one refused.
std::optional<std::string> togetherProblem(const sim::StrategyParams& params, const sim::Scenario& probe) {
  sim::Scenario s = probe;
  eval::overlayStrategyParams(s.strategy_params, params);
  for (const auto& [name, keys] : params) {
    try {
      (void)strategies::makeStrategy(name, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> strategyParamProblem(const std::string& strategy, const std::string& key,
                                                const sim::ParameterValue& value, const sim::Scenario& probe) {
  // `none` flies the plan and reads no parameter; the registry's strategies refuse what they do not read.
  if (strategy == "none") return "none takes no parameter (it flies the plan)";
  sim::Scenario s = probe;
  s.strategy_params[strategy][key] = value;
  try {
    (void)strategies::makeStrategy(strategy, s);
  } catch (const std::invalid_argument& e) {
    return withoutPrefix(e.what(), strategy, key);
  }
  return std::nullopt;
}

sim::StrategyParams readStrategyParamOptions(std::span<const std::string> texts, const std::string& option,
                                             const sim::Scenario& probe) {
  sim::StrategyParams out;
  if (texts.empty()) return out;
  const yaml::Reader reader(option);
  for (const std::string& text : texts) {
    const auto fail = [&](const std::string& what) { throw std::invalid_argument(option + " " + text + ": " + what); };
    const auto eq = text.find('=');
    if (eq == std::string::npos) fail("expected STRATEGY.KEY=VALUE, got no '='");
    const std::string name = text.substr(0, eq);
    const auto dot = name.find('.');
    if (dot == std::string::npos) fail("expected STRATEGY.KEY=VALUE, got no '.' between the strategy and the key");
    const std::string strategy = name.substr(0, dot), key = name.substr(dot + 1), given = text.substr(eq + 1);
    if (strategy.empty()) fail("no strategy before the '.'");
    if (key.empty()) fail("no key after the '.'");
    if (given.empty()) fail("no value after the '='");
    sim::ParameterValue value;
    try {
      value = yaml::parameterValue(reader, yaml::Value{YAML::Node(given), strategy + "." + key, 0});
    } catch (const ScenarioError& e) {
      fail(e.message());
    }
    if (out[strategy].count(key) != 0) fail(strategy + "." + key + " is given twice");
    if (const auto problem = strategyParamProblem(strategy, key, value, probe)) fail(*problem);
    out[strategy][key] = value;
  }
  if (const auto problem = togetherProblem(out, probe)) throw std::invalid_argument(option + ": " + *problem);
  return out;
}

void refuseRightOfWayConflict(const sim::StrategyParams& params, const std::string& right_of_way,
                              const std::string& option, const std::string& right_of_way_option) {
  if (right_of_way.empty()) return;
  for (const auto& [name, keys] : params) {
    const auto it = keys.find("right_of_way");
    if (it == keys.end()) continue;
    const std::string* word = std::get_if<std::string>(&it->second);
    if (word == nullptr || *word != right_of_way)
      throw std::invalid_argument(option + " " + name + ".right_of_way=" + (word ? *word : "?") + " disagrees with " +
                                  right_of_way_option + " " + right_of_way);
  }
}

namespace yaml {

void checkStrategyParams(const Reader& r, const Value& v, const sim::StrategyParams& params, const sim::Scenario& probe) {
  for (auto it = v.node.begin(); it != v.node.end(); ++it) {
    const std::string name = it->first.Scalar();
    const Value sv{it->second, join(v.path, name), lineOf(it->first, v.line)};
    const auto names = strategies::strategyNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      try {
        (void)strategies::makeStrategy(name, probe);  // the registry's words for it, with the names it knows
      } catch (const std::invalid_argument& e) {
        r.fail(sv, e.what());
      }
    }
    for (auto p = sv.node.begin(); p != sv.node.end(); ++p) {
      const std::string key = p->first.Scalar();
      const Value pv{p->second, join(sv.path, key), lineOf(p->first, sv.line)};
      if (const auto problem = strategyParamProblem(name, key, params.at(name).at(key), probe)) r.fail(pv, *problem);
    }
  }
  if (const auto problem = togetherProblem(params, probe)) r.fail(v, *problem);
}

}  // namespace yaml

ojson strategyParamsJson(const sim::StrategyParams& params) {
  ojson j = ojson::object();
  for (const auto& [name, keys] : params) {
    ojson k = ojson::object();
    for (const auto& [key, value] : keys) std::visit([&, &key = key](const auto& x) { k[key] = x; }, value);
    j[name] = k;
  }
  return j;
}

sim::StrategyParams strategyParamsOfJson(const ojson& j, const std::string& where) {
  const auto bad = [&](const std::string& what) { throw std::invalid_argument(where + ": " + what); };
  if (!j.is_object()) bad("expected an object of strategy name to parameters");
  sim::StrategyParams out;
  for (const auto& [name, keys] : j.items()) {
    if (!keys.is_object()) bad(name + ": expected an object of parameter name to value");
    for (const auto& [key, value] : keys.items()) {
      if (value.is_boolean()) out[name][key] = value.get<bool>();
      else if (value.is_string()) out[name][key] = value.get<std::string>();
      else if (value.is_number()) out[name][key] = value.get<double>();
      else bad(name + "." + key + ": expected a number, true / false or a word");
    }
  }
  return out;
}

std::string strategyParamsYaml(const sim::StrategyParams& params) {
  if (params.empty()) return {};
  std::string y = "strategy_params:\n";
  for (const auto& [name, keys] : params) {
    y += "  " + name + ":\n";
    for (const auto& [key, value] : keys) {
      ojson one;
      std::visit([&](const auto& x) { one = x; }, value);
      y += "    " + key + ": " + one.dump() + "\n";
    }
  }
  return y;
}

std::string strategyParamsText(const sim::StrategyParams& params) {
  std::string text;
  for (const auto& [name, keys] : params) {
    for (const auto& [key, value] : keys) {
      ojson one;
      std::visit([&](const auto& x) { one = x; }, value);
      text += (text.empty() ? "" : " ") + name + "." + key + "=" + (one.is_string() ? one.get<std::string>() : one.dump());
    }
  }
  return text;
}

std::string strategyParamsNote(const ojson& summary) {
  if (!summary.contains("strategy_params")) return {};
  return " Strategy parameters over the defaults: `" +
         strategyParamsText(strategyParamsOfJson(summary["strategy_params"], "strategy_params")) + "`.";
}

}  // namespace deconflict::io
