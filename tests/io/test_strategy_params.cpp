// Strategy parameters from a command line (`--strategy-param STRATEGY.KEY=VALUE`, io::readStrategyParamOptions) and
// from an encounter model's `strategy_params:` block: read as a scenario's block reads its values, each checked by
// its strategy before anything is flown, every refusal naming the option and the text (or file, line and key) as
// given; the overrides reach the generated encounters and a resumed sweep, and are written back exactly.
#include <deconflict/io/strategy_params.hpp>

#include <deconflict/encounters/generator.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/sweep.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::io {
namespace {

namespace fs = std::filesystem;

const std::string kDefaultModel = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";

sim::Scenario probe() { return encounters::generateEncounter(encounters::EncounterModel{}, 1, 0).scenario; }

// What readStrategyParamOptions threw for the texts; empty when it read them.
std::string refusal(const std::vector<std::string>& texts) {
  try {
    (void)readStrategyParamOptions(texts, "--strategy-param", probe());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

std::string fileText(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The default model with a strategy_params block appended (its first line is the file's line 33).
fs::path modelWith(const std::string& name, const std::string& block) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_strategy_params";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << fileText(kDefaultModel) << "strategy_params:\n" << block;
  return file;
}

// What loadEncounterModel threw for the model with `block`; the key, line and message checked by the caller.
ScenarioError modelError(const std::string& block) {
  try {
    (void)loadEncounterModel(modelWith("bad.yaml", block));
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << block;
  return ScenarioError("", 0, "", "");
}

TEST(StrategyParamOptions, NumbersFlagsAndWordsAsAFileGivesThem) {
  const sim::StrategyParams p = readStrategyParamOptions(
      std::vector<std::string>{"es-robust.tube_sigma_scale=1.5", "mvp.heading_only=true", "es.right_of_way=rules-of-the-air",
                               "es-robust.model_weight_min=1.5e-1"},
      "--strategy-param", probe());
  EXPECT_EQ(std::get<double>(p.at("es-robust").at("tube_sigma_scale")), 1.5);
  EXPECT_EQ(std::get<double>(p.at("es-robust").at("model_weight_min")), 0.15);
  EXPECT_EQ(std::get<bool>(p.at("mvp").at("heading_only")), true);
  EXPECT_EQ(std::get<std::string>(p.at("es").at("right_of_way")), "rules-of-the-air");
  EXPECT_TRUE(readStrategyParamOptions(std::vector<std::string>{}, "--strategy-param", probe()).empty());
}

TEST(StrategyParamOptions, EachRefusalNamesTheOptionAndTheText) {
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale"}),
            "--strategy-param es-robust.tube_sigma_scale: expected STRATEGY.KEY=VALUE, got no '='");
  EXPECT_EQ(refusal({"es-robust=1.5"}),
            "--strategy-param es-robust=1.5: expected STRATEGY.KEY=VALUE, got no '.' between the strategy and the key");
  EXPECT_EQ(refusal({".tube_sigma_scale=1"}), "--strategy-param .tube_sigma_scale=1: no strategy before the '.'");
  EXPECT_EQ(refusal({"es-robust.=1"}), "--strategy-param es-robust.=1: no key after the '.'");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale="}), "--strategy-param es-robust.tube_sigma_scale=: no value after the '='");
  EXPECT_EQ(refusal({"zigzag.x=1"}),
            "--strategy-param zigzag.x=1: unknown strategy 'zigzag' (known: es, es-robust, fftc, dapf, orca, mvp, none, "
            "clairvoyant)");
  EXPECT_EQ(refusal({"mvp.lookahead=200"}),
            "--strategy-param mvp.lookahead=200: unknown parameter 'lookahead' (known: resolution_factor, lookahead_s, "
            "heading_only, horizontal_only, return_gain_1_s)");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale=-1"}), "--strategy-param es-robust.tube_sigma_scale=-1: -1 must be >= 0");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale=wide"}),
            "--strategy-param es-robust.tube_sigma_scale=wide: wide must be a number");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale=1.5x"}),
            "--strategy-param es-robust.tube_sigma_scale=1.5x: expected a number, got \"1.5x\"");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale=.nan"}),
            "--strategy-param es-robust.tube_sigma_scale=.nan: must be finite, got .nan");
  EXPECT_EQ(refusal({"mvp.heading_only=2"}), "--strategy-param mvp.heading_only=2: 2 must be true or false (or 1 or 0)");
  EXPECT_EQ(refusal({"es.right_of_way=left"}),
            "--strategy-param es.right_of_way=left: left must be none, rules-of-the-air or id");
  EXPECT_EQ(refusal({"none.x=1"}), "--strategy-param none.x=1: none takes no parameter (it flies the plan)");
  EXPECT_EQ(refusal({"es-robust.tube_sigma_scale=1.5", "es-robust.tube_sigma_scale=2"}),
            "--strategy-param es-robust.tube_sigma_scale=2: es-robust.tube_sigma_scale is given twice");
}

TEST(StrategyParamOptions, ARightOfWayAgainstAnotherOptionsIsRefused) {
  const sim::StrategyParams p = readStrategyParamOptions(std::vector<std::string>{"es.right_of_way=id"}, "--strategy-param", probe());
  EXPECT_NO_THROW(refuseRightOfWayConflict(p, "", "--strategy-param", "--right-of-way"));
  EXPECT_NO_THROW(refuseRightOfWayConflict(p, "id", "--strategy-param", "--right-of-way"));
  try {
    refuseRightOfWayConflict(p, "none", "--strategy-param", "--right-of-way");
    ADD_FAILURE() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--strategy-param es.right_of_way=id disagrees with --right-of-way none");
  }
}

TEST(EncounterModelStrategyParams, ReachEveryEncounterAndTheSummaryBlock) {
  const encounters::EncounterModel m =
      loadEncounterModel(modelWith("k.yaml", "  es-robust:\n    tube_sigma_scale: 1.5\n  es: {right_of_way: id}\n"));
  EXPECT_EQ(std::get<double>(m.strategy_params.at("es-robust").at("tube_sigma_scale")), 1.5);
  for (std::uint64_t i = 0; i < 5; ++i)
    EXPECT_EQ(encounters::generateEncounter(m, 3, i).scenario.strategy_params, m.strategy_params);
  EXPECT_EQ(encounterModelJson(m)["strategy_params"].dump(), R"({"es":{"right_of_way":"id"},"es-robust":{"tube_sigma_scale":1.5}})");
  // A model without them writes no key: every existing sweep keeps its bytes.
  EXPECT_FALSE(encounterModelJson(loadEncounterModel(kDefaultModel)).contains("strategy_params"));
}

TEST(EncounterModelStrategyParams, ABadEntryNamesFileLineAndKey) {
  struct Case {
    std::string block, key, message;
    int line;
  };
  const std::vector<Case> cases = {
      {"  es-robust:\n    tube_sigma_scale: -1\n", "strategy_params.es-robust.tube_sigma_scale", "-1 must be >= 0", 35},
      {"  es-robust:\n    horizon_s: 20\n    tube_k: 1\n", "strategy_params.es-robust.tube_k",
       "unknown parameter 'tube_k' (known: horizon_s, model_weight_min", 36},
      {"  es-robust:\n    tube_sigma_scale: 1.5x\n", "strategy_params.es-robust.tube_sigma_scale",
       "expected a number, got \"1.5x\"", 35},
      {"  es-robust:\n    horizon_s: true\n", "strategy_params.es-robust.horizon_s", "true must be a number", 35},
      {"  zigzag:\n    x: 1\n", "strategy_params.zigzag", "unknown strategy 'zigzag' (known: es, es-robust", 34},
      {"  none:\n    x: 1\n", "strategy_params.none.x", "none takes no parameter (it flies the plan)", 35},
      {"  es-robust: 3\n", "strategy_params.es-robust", "expected a mapping of parameter name to value, got \"3\"", 34},
  };
  for (const Case& c : cases) {
    const ScenarioError e = modelError(c.block);
    EXPECT_EQ(e.key(), c.key) << c.block;
    EXPECT_EQ(e.line(), c.line) << c.block;
    EXPECT_EQ(e.message().rfind(c.message, 0), 0u) << e.what();
  }
}

TEST(StrategyParamsJson, ExactBothWaysAndAsAScenarioBlock) {
  sim::StrategyParams p;
  p["es-robust"]["tube_sigma_scale"] = 1.0 / 3.0;
  p["es-robust"]["right_of_way"] = std::string("rules-of-the-air");
  p["mvp"]["heading_only"] = true;
  EXPECT_EQ(strategyParamsOfJson(nlohmann::ordered_json::parse(strategyParamsJson(p).dump()), "here"), p);
  EXPECT_EQ(strategyParamsText(p),
            "es-robust.right_of_way=rules-of-the-air es-robust.tube_sigma_scale=0.3333333333333333 mvp.heading_only=true");
  EXPECT_EQ(strategyParamsYaml({}), "");
  // An encounter's scenario YAML (replay's) holds them, and reads back into them.
  encounters::EncounterModel m;
  m.strategy_params = p;
  const std::string yaml = encounterScenarioYaml(encounters::generateEncounter(m, 2, 5), "es-robust");
  EXPECT_NE(yaml.find(strategyParamsYaml(p)), std::string::npos);
  EXPECT_EQ(loadScenarioText(yaml, "encounter.yaml").scenario.strategy_params, p);
  try {
    (void)strategyParamsOfJson(nlohmann::ordered_json::parse(R"({"es": {"right_of_way": null}})"), "summary.json");
    ADD_FAILURE() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "summary.json: es.right_of_way: expected a number, true / false or a word");
  }
}

// The command line's parameters are the sweep's settings: a resumed sweep flies with them, and a given one must
// agree with them.
TEST(StrategyParamOptions, AResumedSweepKeepsThemAndRefusesOthers) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_strategy_params" / "resume";
  fs::remove_all(dir);
  SweepOptions o;
  o.model = kDefaultModel;
  o.encounters = 3;
  o.strategy = "es-robust";
  o.strategy_params = {"es-robust.tube_sigma_scale=1.5"};
  o.out = dir.string();
  {
    const OpenedSweep opened = openSweep(o, true);
    EXPECT_EQ(std::get<double>(opened.spec.strategy_params.at("es-robust").at("tube_sigma_scale")), 1.5);
  }
  SweepOptions r;
  r.resume = dir.string();
  EXPECT_EQ(openSweep(r, false).spec.strategy_params, readStrategyParamOptions(o.strategy_params, "x", probe()));
  r.strategy_params = {"es-robust.tube_sigma_scale=1.50"};
  EXPECT_NO_THROW((void)openSweep(r, false));
  r.strategy_params = {"es-robust.tube_sigma_scale=2"};
  try {
    (void)openSweep(r, false);
    ADD_FAILURE() << "no refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "sweep --resume " + dir.string() +
                                         ": --strategy-param es-robust.tube_sigma_scale=2 disagrees with the sweep's "
                                         "strategy parameters (es-robust.tube_sigma_scale=1.5) (options may be left "
                                         "out: the directory has them)");
  }
}

}  // namespace
}  // namespace deconflict::io
