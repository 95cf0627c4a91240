// The .daa command lines (docs/interop.md): `run FILE.daa` with --r-safe-m, --c-r and --settings, and `export-daa`,
// exercised through the real executable on scenarios/daa/head_on.daa.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using namespace deconflict::cli_test;

const std::string kHeadOn = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/daa/head_on.daa";

nlohmann::json summaryOf(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  return nlohmann::json::parse(f);
}

fs::path writeSettings(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / "settings.yaml";
  std::ofstream(p) << text;
  return p;
}

TEST(DaaCli, RunFliesTheRecordedEncounterWithTheChosenStrategy) {
  const fs::path es = scratch("daa-es"), none = scratch("daa-none");
  const Output a = shell(kCli + " run " + kHeadOn + " --strategy es --out " + es.string());
  ASSERT_EQ(a.status, 0) << a.text;
  const Output b = shell(kCli + " run " + kHeadOn + " --strategy none --out " + none.string());
  ASSERT_EQ(b.status, 0) << b.text;
  const auto s = summaryOf(es), n = summaryOf(none);
  EXPECT_EQ(s["scenario"], "head_on");
  EXPECT_EQ(s["strategy"], "es");
  EXPECT_EQ(s["r_safe_m"].get<double>(), 556.0);  // the library's default
  EXPECT_FALSE(s["loss_of_separation"].get<bool>());
  EXPECT_GE(s["d_min_m"].get<double>(), 556.0);
  // Without avoidance the recorded intruder passes 150 m east of the recorded ownship (docs/interop.md).
  EXPECT_NEAR(n["d_min_m"].get<double>(), 150.1, 0.1);
  EXPECT_TRUE(n["loss_of_separation"].get<bool>());
}

TEST(DaaCli, RSafeAndCrFlagsSetTheAvoidance) {
  const fs::path out = scratch("daa-r500");
  const Output o = shell(kCli + " run " + kHeadOn + " --r-safe-m 500 --c-r 0.03 --strategy es --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["r_safe_m"].get<double>(), 500.0);
  EXPECT_EQ(s["c_r"].get<double>(), 0.03);
  EXPECT_NEAR(s["alert_threshold_m"].get<double>(), 515.0, 1e-9);
  EXPECT_GE(s["d_min_m"].get<double>(), 500.0);
}

TEST(DaaCli, SettingsFileGivesWhatTheFileDoesNotHoldAndTheFlagsGoOverIt) {
  const fs::path dir = scratch("daa-settings");
  const fs::path settings =
      writeSettings(dir, "t_sam_s: 2\ndt_s: 0.02\navoidance:\n  r_safe_m: 400\n  c_r: 0.02\nlimits:\n  bank_max_deg: 30\n");
  const fs::path out = dir / "run";
  const Output o = shell(kCli + " run " + kHeadOn + " --settings " + settings.string() + " --r-safe-m 450 --out " +
                         out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["strategy"], "es");  // the default of a .daa file
  EXPECT_EQ(s["r_safe_m"].get<double>(), 450.0);
  EXPECT_EQ(s["c_r"].get<double>(), 0.02);
  EXPECT_EQ(s["t_sam_s"].get<double>(), 2.0);
  EXPECT_EQ(s["dt_s"].get<double>(), 0.02);
  EXPECT_EQ(s["limits"]["bank_max_deg"].get<double>(), 30.0);
}

TEST(DaaCli, BadSettingsStopWithFileLineKeyAndWriteNothing) {
  const fs::path dir = scratch("daa-bad-settings");
  const fs::path settings = writeSettings(dir, "avoidance:\n  r_safe_m: -5\n");
  const fs::path out = dir / "run";
  const Output o = shell(kCli + " run " + kHeadOn + " --settings " + settings.string() + " --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(settings.string() + ":2: avoidance.r_safe_m:"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out));
  // The flags' own checks, before anything is read.
  EXPECT_NE(shell(kCli + " run " + kHeadOn + " --r-safe-m -1 --out " + out.string()).status, 0);
  EXPECT_FALSE(fs::exists(out));
}

TEST(DaaCli, DaaFlagsOnAScenarioYamlAreRefused) {
  const fs::path out = scratch("daa-flags-on-yaml");
  const Output o = shell(kCli + " run " + kScenarios + "/case1.yaml --r-safe-m 500 --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("are for .daa files"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DaaCli, ExportDaaWritesTheRunAsADaaFileThatRunReadsBack) {
  const fs::path out = scratch("daa-export");
  ASSERT_EQ(shell(kCli + " run " + kHeadOn + " --strategy es --out " + out.string()).status, 0);
  const Output d = shell(kCli + " export-daa " + out.string());
  ASSERT_EQ(d.status, 0) << d.text;
  const fs::path daa = out / "head_on.daa";  // RUN_DIR/<scenario>.daa
  EXPECT_NE(d.text.find(daa.string()), std::string::npos) << d.text;
  ASSERT_TRUE(fs::exists(daa));
  std::ifstream f(daa);
  std::string line, header;
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#') {
      header = line;
      break;
    }
  EXPECT_EQ(header, "NAME sx sy sz vx vy vz time");

  const fs::path named = out / "elsewhere" / "flown.daa";
  ASSERT_EQ(shell(kCli + " export-daa " + out.string() + " -o " + named.string()).status, 0);
  ASSERT_TRUE(fs::exists(named));
  // Read back as an encounter: the ownship's plan is now the path ES flew, which `none` follows at a safe distance.
  const fs::path again = scratch("daa-export-again");
  const Output r = shell(kCli + " run " + named.string() + " --strategy none --out " + again.string());
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NEAR(summaryOf(again)["d_min_m"].get<double>(), summaryOf(out)["d_min_m"].get<double>(), 1.0);
}

TEST(DaaCli, ExportDaaOfADirectoryWithoutARunFails) {
  const fs::path empty = scratch("daa-export-empty");
  fs::create_directories(empty);
  const Output o = shell(kCli + " export-daa " + empty.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("summary.json"), std::string::npos) << o.text;
}

}  // namespace
