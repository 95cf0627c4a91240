// A model's chosen well-clear volume and alerting through the commands that rebuild or repeat its encounters:
// `replay` keeps a custom `alerting:` block (it kept `well_clear:` only), and `degrade` counts and names its losses
// against the volume (it said "d_min < r_safe" whatever the volume). Models of our own making.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace {

using namespace deconflict::cli_test;

// The default model's encounters under a cylinder volume, a 600 ft / 150 ft NMAC and one alert level of our own.
const std::string kModel =
    "name: custom-volume\n"
    "well_clear: {volume: cylinder, dthr_m: 600, zthr_m: 150, nmac: {dthr_m: 180, zthr_m: 45}}\n"
    "alerting:\n"
    "  lookahead_s: 0\n"
    "  hysteresis_s: 2\n"
    "  m: 1\n"
    "  n: 2\n"
    "  levels:\n"
    "    - {volume: cylinder, dthr_m: 1500.5, zthr_m: 250, alerting_time_s: 40, early_alerting_time_s: 45}\n"
    "    - {volume: sphere, radius_m: 700.25, alerting_time_s: 20}\n";

fs::path writeModel(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path model = dir / "model.yaml";
  std::ofstream(model) << kModel;
  return model;
}

TEST(VolumeCli, ReplayKeepsTheModelsAlertingAndWellClear) {
  const fs::path dir = scratch("replay-alerting");
  const fs::path model = writeModel(dir);
  const Output sw = shell(kCli + " sweep --model " + model.string() + " --encounters 3 --seed 11 --strategy es --out " +
                          (dir / "sweep").string());
  ASSERT_EQ(sw.status, 0) << sw.text;
  const fs::path replay = dir / "replay";
  const Output r = shell(kCli + " replay " + (dir / "sweep").string() + " --encounter 2 --strategy es --out " +
                         replay.string());
  ASSERT_EQ(r.status, 0) << r.text;
  const nlohmann::json s = jsonFile(replay / "summary.json");
  const nlohmann::json a = s["alerting"];
  EXPECT_TRUE(a["lookahead_s"].is_null()) << a;  // unlimited, written as 0 in encounter.yaml
  EXPECT_EQ(a["hysteresis_s"], 2);
  EXPECT_EQ(a["alerting_m"], 1);
  EXPECT_EQ(a["alerting_n"], 2);
  ASSERT_EQ(a["levels"].size(), 2u);
  EXPECT_EQ(a["levels"][0], nlohmann::json::parse(R"({"volume": "cylinder", "dthr_m": 1500.5, "zthr_m": 250,
                                                       "alerting_time_s": 40, "early_alerting_time_s": 45})"));
  EXPECT_EQ(a["levels"][1], nlohmann::json::parse(R"({"volume": "sphere", "radius_m": 700.25,
                                                       "alerting_time_s": 20, "early_alerting_time_s": 20})"));
  EXPECT_EQ(s["well_clear"]["volume"], "cylinder");
  EXPECT_EQ(s["well_clear"]["dthr_m"], 600);
  // The YAML it wrote flies again to the same alerting.
  const fs::path again = dir / "again";
  ASSERT_EQ(shell(kCli + " run " + (replay / "encounter.yaml").string() + " --out " + again.string()).status, 0);
  EXPECT_EQ(jsonFile(again / "summary.json")["alerting"], a);
  EXPECT_EQ(jsonFile(again / "summary.json")["first_alert_level_s"], s["first_alert_level_s"]);
}

TEST(VolumeCli, DegradeCountsAndNamesLossesAgainstTheModelsVolume) {
  const fs::path dir = scratch("degrade-volume");
  const fs::path model = writeModel(dir);
  const Output d = shell(kCli + " degrade --model " + model.string() + " --encounters 12 --seed 4 --strategy none,es "
                         "--levels perfect --out " + (dir / "degrade").string());
  ASSERT_EQ(d.status, 0) << d.text;
  const nlohmann::json j = jsonFile(dir / "degrade" / "degrade.json");
  EXPECT_EQ(j["well_clear"]["volume"], "cylinder");
  EXPECT_EQ(j["well_clear"]["nmac"]["dthr_m"], 180);
  EXPECT_EQ(j["r_collision"], "inside the NMAC cylinder: horizontal distance < 180 m and vertical < 45 m");
  EXPECT_FALSE(j.contains("r_collision_fraction"));
  // The same encounters swept at the same (perfect) level: the same losses, near collisions and depth figure.
  const Output sw = shell(kCli + " sweep --model " + model.string() + " --encounters 12 --seed 4 --strategy es --out " +
                          (dir / "sweep").string());
  ASSERT_EQ(sw.status, 0) << sw.text;
  const nlohmann::json s = jsonFile(dir / "sweep" / "summary.json");
  EXPECT_EQ(j["loss_of_separation_definition"], s["loss_of_separation_definition"]);
  int compared = 0;
  for (const auto& r : j["results"]) {
    for (const auto& p : s["per_strategy"]) {
      if (p["strategy"] != r["strategy"]) continue;
      EXPECT_EQ(r["loss_of_separation"]["count"], p["loss_of_separation"]["count"]) << r["strategy"];
      EXPECT_EQ(r["near_collision"]["count"], p["near_collision"]["count"]) << r["strategy"];
      EXPECT_NEAR(r["well_clear_ratio_p50"].get<double>(), p["well_clear_ratio"]["p50"].get<double>(), 1e-6) << r["strategy"];
      EXPECT_FALSE(r.contains("d_min_over_r_safe_p50"));
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2);
  const std::string md = fileText(dir / "degrade" / "degrade.md");
  EXPECT_NE(md.find("Loss of separation: well-clear ratio < 1: inside the cylinder volume"), std::string::npos) << md;
  EXPECT_EQ(md.find("d_min < r_safe"), std::string::npos) << md;
}

}  // namespace
