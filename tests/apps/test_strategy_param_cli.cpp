// `--strategy-param STRATEGY.KEY=VALUE` on every command that flies a strategy, and `strategy_params:` in encounter
// model files (docs/design.md section 7), through the real executable: the override reaches the
// strategy (the flight differs from the default's and is the model file's byte for byte), the command line goes
// over the file, the summaries say what was flown, replay flies it again exactly, and a bad entry names the option
// and the text as given with nothing written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace deconflict::cli_test;

const std::string kModels = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters";

// The default model with the tube's k at 1.5 in its own strategy_params block.
fs::path modelWithK(const fs::path& dir, const std::string& k) {
  fs::create_directories(dir);
  const fs::path file = dir / ("k" + k + ".yaml");
  std::ofstream(file) << fileText(kModels + "/default.yaml") << "strategy_params:\n  es-robust:\n    tube_sigma_scale: "
                      << k << "\n";
  return file;
}

std::string sweep(const std::string& model, const fs::path& out, const std::string& extra) {
  const Output o = shell(kCli + " sweep --model " + model + " --sensing adsb-poor --encounters 40 --seed 1 " +
                         "--strategy es-robust --out " + out.string() + " " + extra);
  EXPECT_EQ(o.status, 0) << o.text;
  return fileText(out / "encounters.jsonl");
}

TEST(CliStrategyParam, SweepOverrideReachesTheStrategyAndIsTheModelFilesByteForByte) {
  const fs::path dir = scratch("strategy-param-sweep");
  const std::string model = kModels + "/default.yaml";
  const std::string defaults = sweep(model, dir / "default", "");
  const std::string option = sweep(model, dir / "option", "--strategy-param es-robust.tube_sigma_scale=1.5");
  const std::string file = sweep(modelWithK(dir, "1.5").string(), dir / "file", "");
  ASSERT_FALSE(defaults.empty());
  EXPECT_NE(option, defaults);  // the tube's k reached the strategy
  EXPECT_EQ(option, file);
  // The command line over the file: k back at the default's 2 flies the default's encounters.
  EXPECT_EQ(sweep(modelWithK(dir, "1.5").string(), dir / "over", "--strategy-param es-robust.tube_sigma_scale=2"),
            defaults);
  // What was flown is in the summary: the parameters over the defaults (and the model file's in its model block).
  const nlohmann::json s = jsonFile(dir / "option" / "summary.json");
  EXPECT_EQ(s["strategy_params"].dump(), R"({"es-robust":{"tube_sigma_scale":1.5}})");
  EXPECT_FALSE(s["model"].contains("strategy_params"));
  EXPECT_EQ(jsonFile(dir / "file" / "summary.json")["model"]["strategy_params"].dump(),
            R"({"es-robust":{"tube_sigma_scale":1.5}})");
  EXPECT_EQ(jsonFile(dir / "over" / "summary.json")["strategy_params"].dump(), R"({"es-robust":{"tube_sigma_scale":2.0}})");
  EXPECT_FALSE(jsonFile(dir / "default" / "summary.json").contains("strategy_params"));
  EXPECT_NE(fileText(dir / "option" / "summary.md").find("Strategy parameters over the defaults: `es-robust.tube_sigma_scale=1.5`."),
            std::string::npos);
  // replay flies the encounter with them: its sweep line again, exactly.
  const Output r = shell(kCli + " replay " + (dir / "option").string() + " --encounter 2 --strategy es-robust --out " +
                         (dir / "replay").string());
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("reproduced exactly"), std::string::npos) << r.text;
  EXPECT_NE(fileText(dir / "replay" / "encounter.yaml").find("strategy_params:\n  es-robust:\n    tube_sigma_scale: 1.5\n"),
            std::string::npos);
}

TEST(CliStrategyParam, DegradeSwarmAndRunTakeIt) {
  const fs::path dir = scratch("strategy-param-commands");
  const Output d = shell(kCli + " degrade --model " + kModels + "/default.yaml --encounters 20 --strategy es-robust " +
                         "--levels adsb-poor --strategy-param es-robust.model_weight_min=0.15 --out " +
                         (dir / "degrade").string());
  ASSERT_EQ(d.status, 0) << d.text;
  EXPECT_EQ(jsonFile(dir / "degrade" / "degrade.json")["strategy_params"].dump(), R"({"es-robust":{"model_weight_min":0.15}})");
  EXPECT_NE(d.text.find("Strategy parameters over the defaults: `es-robust.model_weight_min=0.15`."), std::string::npos);
  const Output w = shell(kCli + " swarm circle --agents 4 --strategy es-robust --strategy-param es-robust.hysteresis_m=10 " +
                         "--out " + (dir / "swarm").string());
  ASSERT_EQ(w.status, 0) << w.text;
  EXPECT_EQ(jsonFile(dir / "swarm" / "summary.json")["strategy_params"].dump(), R"({"es-robust":{"hysteresis_m":10.0}})");
  EXPECT_NE(fileText(dir / "swarm" / "scenario.yaml").find("strategy_params:\n  es-robust:\n    hysteresis_m: 10.0\n"),
            std::string::npos);
  const Output r = shell(kCli + " run " + kScenarios + "/case1.yaml --strategy mvp --strategy-param mvp.lookahead_s=120 " +
                         "--strategy-param mvp.heading_only=true --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.text;
  const nlohmann::json s = jsonFile(dir / "run" / "summary.json");
  EXPECT_EQ(s["strategy_params"].dump(), R"({"mvp":{"heading_only":true,"lookahead_s":120.0}})");
  EXPECT_EQ(s["strategy_parameters"]["lookahead_s"], 120.0);
}

// A bad entry stops every command before anything is flown or written, naming the option and the text.
TEST(CliStrategyParam, ABadEntryNamesTheOptionAndTheTextAndWritesNothing) {
  const fs::path dir = scratch("strategy-param-bad");
  const std::string model = " --model " + kModels + "/default.yaml";
  const std::vector<std::string> commands = {
      "sweep" + model + " --encounters 5", "degrade" + model + " --encounters 5 --levels perfect",
      "swarm circle --agents 4", "run " + kScenarios + "/case1.yaml"};
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"es-robust.tube_sigma_scale", "--strategy-param es-robust.tube_sigma_scale: expected STRATEGY.KEY=VALUE, got no '='"},
      {"zigzag.k=1", "--strategy-param zigzag.k=1: unknown strategy 'zigzag' (known: es, es-robust, fftc, dapf, orca, "
                     "mvp, none, clairvoyant)"},
      {"es-robust.tube_k=1.5", "--strategy-param es-robust.tube_k=1.5: unknown parameter 'tube_k' (known: horizon_s, "
                               "model_weight_min, "},
      {"es-robust.tube_sigma_scale=wide", "--strategy-param es-robust.tube_sigma_scale=wide: wide must be a number"},
  };
  int refused = 0;
  for (const std::string& command : commands) {
    for (const auto& [text, message] : cases) {
      const fs::path out = dir / std::to_string(refused);
      const Output o = shell(kCli + " " + command + " --strategy-param " + text + " --out " + out.string());
      EXPECT_NE(o.status, 0) << command << " " << text;
      EXPECT_NE(o.text.find("deconflict: " + message), std::string::npos) << command << "\n" << o.text;
      EXPECT_FALSE(fs::exists(out)) << command << " " << text;
      ++refused;
    }
  }
  EXPECT_EQ(refused, 16);
  // Both a rule option and a parameter for the same rule must agree.
  const Output o = shell(kCli + " sweep" + model + " --encounters 5 --strategy es --right-of-way id " +
                         "--strategy-param es.right_of_way=none --out " + (dir / "rule").string());
  EXPECT_NE(o.text.find("deconflict: --strategy-param es.right_of_way=none disagrees with --right-of-way id"),
            std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(dir / "rule"));
  // A bad model-file entry: file:line: strategy_params.es-robust.key: what.
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << fileText(kModels + "/default.yaml") << "strategy_params:\n  es-robust:\n    tube_sigma_scale: -1\n";
  const Output f = shell(kCli + " sweep --model " + (dir / "bad.yaml").string() + " --encounters 5 --out " + (dir / "file").string());
  EXPECT_NE(f.text.find("deconflict: " + (dir / "bad.yaml").string() + ":35: strategy_params.es-robust.tube_sigma_scale: -1 must be >= 0"),
            std::string::npos) << f.text;
  EXPECT_FALSE(fs::exists(dir / "file"));
}

}  // namespace
