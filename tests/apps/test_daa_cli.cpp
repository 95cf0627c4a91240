// The .daa command lines (docs/interop.md): `run FILE.daa` with --r-safe-m, --c-r and --settings, and `export-daa`,
// exercised through the real executable on scenarios/daa/head_on.daa.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

TEST(DaaCli, ADaidalusConfIsReadAndItsUnmappedKeysWarnedInOneLine) {
  // The reader of old refused it ("expected a mapping of settings").
  const fs::path dir = scratch("daa-conf");
  fs::create_directories(dir);
  const fs::path conf = dir / "ours.conf";
  std::ofstream(conf) << "# ours, in DAIDALUS's syntax\nturn_rate = 4.0 [deg/s]\nmax_hs = 200 [knot]\n"
                         "step_hdir = 1.0 [deg]\nca_factor = 0.1\n";
  const fs::path out = dir / "run";
  const Output o = shell(kCli + " run " + kHeadOn + " --settings " + conf.string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const std::string warning = conf.string() + ": 2 DAIDALUS keys do not map onto deconflict's settings and are not "
                              "used: step_hdir, ca_factor";
  EXPECT_NE(o.text.find("warning: " + warning + "\n"), std::string::npos) << o.text;
  const auto s = summaryOf(out);
  EXPECT_DOUBLE_EQ(s["limits"]["turn_rate_max_deg_s"].get<double>(), 4.0);
  EXPECT_NEAR(s["limits"]["speed_max_mps"].get<double>(), 200 * 1852.0 / 3600.0, 1e-6);
  EXPECT_EQ(s["warnings"], nlohmann::json::array({warning}));
}

TEST(DaaCli, AConfsWellClearThresholdsSetTheLossVolume) {
  // DWC thresholds of our own (DTHR 2000 ft, ZTHR 600 ft, TTHR 20 s) on a corrective level: head_on's intruder
  // passes 150 m aside and 0 ft at 60 s, a loss of that volume, reported against it. The old reader kept the sphere.
  const fs::path dir = scratch("daa-conf-dwc");
  fs::create_directories(dir);
  const fs::path conf = dir / "dwc.conf";
  std::ofstream(conf) << "alerters = Mine\nMine_alert_1_region = NEAR\nMine_alert_1_alerting_time = 40 [s]\n"
                         "Mine_alert_1_detector = det_1\nMine_det_1_WCV_DTHR = 2000 [ft]\nMine_det_1_WCV_ZTHR = 600 [ft]\n"
                         "Mine_det_1_WCV_TTHR = 20 [s]\nMine_det_1_WCV_TCOA = 0 [s]\n"
                         "Mine_load_core_detection_det_1 = gov.nasa.larcfm.ACCoRD.WCV_TAUMOD\n"
                         "step_hdir = 1.0 [deg]\nrecovery_hs = true\n";
  const fs::path out = dir / "run";
  const Output o = shell(kCli + " run " + kHeadOn + " --strategy none --settings " + conf.string() + " --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("warning: " + conf.string() + ": 2 DAIDALUS keys do not map onto deconflict's settings and are "
                        "not used: step_hdir, recovery_hs\n"), std::string::npos) << o.text;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["well_clear"]["volume"], "do365");
  EXPECT_NEAR(s["well_clear"]["dmod_m"].get<double>(), 609.6, 1e-9);
  EXPECT_NEAR(s["well_clear"]["zthr_m"].get<double>(), 182.88, 1e-9);
  EXPECT_NEAR(s["well_clear"]["tthr_s"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(s["alerting"]["levels"][0]["dmod_m"], s["well_clear"]["dmod_m"]);
}

// docs/interop.md's alert table: `run --strategy none`'s first_alert_level_s on every encounter of the table against
// the figures scripts/alert-first-times.py computes by hand from DO-365's definitions (its own violation test on each
// sample's straight-line projection, 2 of 4). The six straight-line encounters are written here as that script
// writes them; the recorded ones (several intruders, a turning intruder, late traffic) are scenarios/daa files, flown
// with --replay-ownship.
TEST(DaaCli, FirstAlertLevelTimesAreTheHandFiguresOfTheInteropTable) {
  struct Case {
    std::string name;
    std::string file;  // a scenarios/daa file, or empty: the straight-line encounter `yaml` below
    std::string yaml;
    std::array<double, 3> hand;  // -1: never (null)
  };
  const auto straight = [](const std::string& own, const std::string& intruder) {
    return "duration_s: 150\ndt_s: 0.01\nt_sam_s: 1\navoidance: {r_safe_m: 556, c_r: 0.0}\nownship: {id: own, " + own +
           "}\nintruders:\n  - {id: b, " + intruder + "}\nwell_clear: {volume: do365}\n";
  };
  const std::string own50 = "position_m: [0, 0, 1000], velocity_mps: [50, 0, 0]";
  const std::vector<Case> cases = {
      {"head-on", "", straight(own50, "position_m: [10000, 0, 1000], velocity_mps: [-50, 0, 0]"), {8, 8, 38}},
      {"crossing", "", straight("position_m: [-6000, 0, 1000], velocity_mps: [50, 0, 0]",
                                "position_m: [0, -7200, 1000], velocity_mps: [0, 60, 0]"), {26, 26, 56}},
      {"overtaking", "", straight("position_m: [0, 0, 1000], velocity_mps: [60, 0, 0]",
                                  "position_m: [5000, 100, 1000], velocity_mps: [30, 0, 0]"), {51, 51, 81}},
      {"vertical", "", straight(own50, "position_m: [0, 0, 1304.8], velocity_mps: [50, 0, -2]"), {0, 30, 60}},
      {"near-miss-1300m", "", straight(own50, "position_m: [8000, 1300, 1000], velocity_mps: [-50, 0, 0]"), {-1, -1, -1}},
      {"climbing-head-on", "", straight(own50, "position_m: [9000, 200, 700], velocity_mps: [-50, 0, 3]"), {0, 0, 31}},
      {"two_intruders", "two_intruders.daa", "", {0, 28, 58}},
      {"turning_intruder", "turning_intruder.daa", "", {49, 49, 58}},
      {"late_traffic", "late_traffic.daa", "", {40, 40, 40}},
  };
  const fs::path dir = scratch("alert-table");
  fs::create_directories(dir);
  for (const Case& c : cases) {
    std::string input = (fs::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "daa" / c.file).string() + " --replay-ownship";
    if (c.file.empty()) {
      input = (dir / (c.name + ".yaml")).string();
      std::ofstream(input) << "name: " << c.name << "\n" << c.yaml;
    }
    const fs::path out = dir / c.name;
    const Output o = shell(kCli + " run " + input + " --strategy none --out " + out.string());
    ASSERT_EQ(o.status, 0) << c.name << ": " << o.text;
    const nlohmann::json first = summaryOf(out)["first_alert_level_s"];
    for (int level = 1; level <= 3; ++level) {
      const nlohmann::json& got = first[std::to_string(level)];
      const double want = c.hand[static_cast<std::size_t>(level - 1)];
      if (want < 0.0) {
        EXPECT_TRUE(got.is_null()) << c.name << " level " << level << ": " << got;
      } else {
        EXPECT_EQ(got, want) << c.name << " level " << level;
      }
    }
  }
}

TEST(DaaCli, OwnshipDurationAndReplayFlags) {
  const fs::path out = scratch("daa-flags");
  const Output o = shell(kCli + " run " + kHeadOn + " --ownship Intruder --duration-s 120 --strategy none "
                         "--replay-ownship --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["ownship"], "Intruder");
  EXPECT_EQ(s["intruders"], nlohmann::json::array({"Ownship"}));
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 120.0);
  EXPECT_DOUBLE_EQ(s["recorded_until_s"].get<double>(), 100.0);
  // Replayed, the recorded encounter's closest approach: 150 m at 60 s, as `none` from the other side.
  EXPECT_NEAR(s["d_min_m"].get<double>(), 150.1, 0.1);
  EXPECT_FALSE(s.contains("warnings"));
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

TEST(DaaCli, ExportDaaConfWritesAConfigurationThatSettingsReadsBack) {
  const fs::path out = scratch("daa-export-conf");
  ASSERT_EQ(shell(kCli + " run " + kHeadOn + " --strategy none --out " + out.string()).status, 0);
  const fs::path conf = out / "monitor.conf";
  const Output d = shell(kCli + " export-daa " + out.string() + " --conf " + conf.string());
  ASSERT_EQ(d.status, 0) << d.text;
  EXPECT_NE(d.text.find("wrote " + conf.string()), std::string::npos) << d.text;
  const fs::path again = scratch("daa-export-conf-again");
  const Output r = shell(kCli + " run " + kHeadOn + " --strategy none --settings " + conf.string() + " --out " + again.string());
  ASSERT_EQ(r.status, 0) << r.text;
  // Every key it writes maps back, the levels' regions too. The run's sphere is no level's volume: the conf says so,
  // and DAIDALUS (and --settings) take the corrective level's (NEAR: the third) as the loss volume.
  EXPECT_EQ(r.text.find("not used"), std::string::npos) << r.text;
  EXPECT_NE(fileText(conf).find("# the run's well clear (sphere radius_m 556) is no level's volume"), std::string::npos);
  EXPECT_EQ(summaryOf(again)["well_clear"]["volume"], "do365");
  EXPECT_EQ(summaryOf(again)["alerting"], summaryOf(out)["alerting"]);
  EXPECT_EQ(summaryOf(again)["first_alert_level_s"], summaryOf(out)["first_alert_level_s"]);
}

TEST(DaaCli, ExportDaaOfADirectoryWithoutARunFails) {
  const fs::path empty = scratch("daa-export-empty");
  fs::create_directories(empty);
  const Output o = shell(kCli + " export-daa " + empty.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("summary.json"), std::string::npos) << o.text;
}

}  // namespace
