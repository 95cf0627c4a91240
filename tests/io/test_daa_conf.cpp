// DAIDALUS configurations (`key = value [unit]`, '#' comments) as settings: the keys that map onto ours are read in
// their units, every other key is listed in one warning line, a bad value names its line and key. The same reader
// takes the parameter lines at the top of a .daa. Files of our own making, in DAIDALUS's syntax.
#include <deconflict/io/daa.hpp>

#include <deconflict/io/summary.hpp>

#include "daa_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <variant>

namespace deconflict::io {
namespace {

// What loadDaaSettings throws on a file `name` holding `text`, into `o` (a test failure when it throws nothing).
ScenarioError settingsErrorOf(const std::string& name, const std::string& text, DaaOptions& o) {
  try {
    loadDaaSettings(writeFile(name, text), o);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << name << ": no error";
  return ScenarioError(name, 0, "", "no error");
}

const std::string kConf =
    "# Our own configuration, in DAIDALUS's syntax\n"
    "lookahead_time = 120.0 [s]\n"              // line 2
    "left_hdir = 180.0 [deg]\n"                  // line 3: bands (not mapped)
    "min_hs = 60.0 [knot]\n"                     // line 4
    "max_hs = 250.0 [knot]\n"                    // line 5
    "min_alt = 100.0 [ft]\n"                     // line 6: no altitude limits here
    "horizontal_accel = 2.0 [m/s^2]\n"           // line 7
    "vertical_accel = 0.25 [G]\n"                // line 8
    "turn_rate = 3.0 [deg/s]\n"                  // line 9
    "bank_angle = 30.0 [deg]\n"                  // line 10
    "vertical_rate = 1000.0 [fpm]\n"             // line 11
    "h_pos_z_score = 1.5\n"                      // line 12
    "v_vel_z_score = 2.25   # the largest z-score\n"  // line 13
    "ca_bands = true\n";                         // line 14

TEST(DaaConf, KeysThatMapAreReadInTheirUnits) {
  DaaOptions o;
  loadDaaSettings(writeFile("ours.conf", kConf), o);
  EXPECT_DOUBLE_EQ(o.limits.speed_min_mps, 60.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(o.limits.speed_max_mps, 250.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(o.limits.acceleration_max_mps2, 2.0);
  EXPECT_DOUBLE_EQ(o.limits.turn_rate_max_rad_s, degToRad(3.0));
  EXPECT_DOUBLE_EQ(o.limits.bank_max_rad, degToRad(30.0));
  ASSERT_TRUE(o.vertical_rate_mps && o.vertical_accel_mps2);
  EXPECT_DOUBLE_EQ(*o.vertical_rate_mps, 1000.0 * 0.3048 / 60.0);
  EXPECT_DOUBLE_EQ(*o.vertical_accel_mps2, 0.25 * 9.80665);
  EXPECT_EQ(std::get<double>(o.strategy_params.at("es-robust").at("tube_sigma_scale")), 2.25);
}

TEST(DaaConf, EveryKeyThatDoesNotMapIsListedInOneWarningLine) {
  DaaOptions o;
  const fs::path p = writeFile("ours.conf", kConf);
  loadDaaSettings(p, o);
  ASSERT_EQ(o.warnings.size(), 1u);
  EXPECT_EQ(o.warnings[0], p.string() + ": 3 DAIDALUS keys do not map onto deconflict's settings and are not used: "
                                        "left_hdir, min_alt, ca_bands");
}

// An alerter of our own in DAIDALUS's syntax: two levels, one WCV_TAUMOD and one CDCylinder; a second alerter whose
// keys are not used.
const std::string kAlerterConf =
    "lookahead_time = 90 [s]\n"
    "hysteresis_time = 3 [s]\n"
    "persistence_time = 2 [s]\n"
    "alerting_m = 3\n"
    "alerting_n = 5\n"
    "alerters = Ours, Spare\n"
    "Ours_alert_1_region = MID\n"
    "Ours_alert_1_alerting_time = 40 [s]\n"
    "Ours_alert_1_early_alerting_time = 60 [s]\n"
    "Ours_alert_1_detector = det_1\n"
    "Ours_det_1_WCV_DTHR = 0.5 [nmi]\n"
    "Ours_det_1_WCV_ZTHR = 500 [ft]\n"
    "Ours_det_1_WCV_TTHR = 20 [s]\n"
    "Ours_det_1_WCV_TCOA = 5 [s]\n"
    "Ours_load_core_detection_det_1 = gov.nasa.larcfm.ACCoRD.WCV_TAUMOD\n"
    "Ours_alert_2_alerting_time = 20 [s]\n"
    "Ours_alert_2_detector = det_2\n"
    "Ours_det_2_D = 1000 [ft]\n"
    "Ours_det_2_H = 200 [ft]\n"
    "Ours_load_core_detection_det_2 = gov.nasa.larcfm.ACCoRD.CDCylinder\n"
    "Spare_alert_1_alerting_time = 10 [s]\n";

TEST(DaaConf, TheFirstAlerterAndItsLevelsBecomeTheAlertMonitors) {
  DaaOptions o;
  const fs::path p = writeFile("alerter.conf", kAlerterConf);
  loadDaaSettings(p, o);
  const core::AlertingParams& a = o.alerting;
  EXPECT_DOUBLE_EQ(a.lookahead_s, 90);
  EXPECT_DOUBLE_EQ(a.hysteresis_s, 3);
  EXPECT_DOUBLE_EQ(a.persistence_s, 2);
  EXPECT_EQ(a.m, 3);
  EXPECT_EQ(a.n, 5);
  ASSERT_EQ(a.level_count, 2);
  const core::WellClearVolume& w = a.levels[0].volume;
  EXPECT_EQ(w.kind, core::VolumeKind::kDo365);
  EXPECT_DOUBLE_EQ(w.dmod_m, 926.0);
  EXPECT_DOUBLE_EQ(w.hmd_m, 926.0);
  EXPECT_DOUBLE_EQ(w.zthr_m, 500 * 0.3048);
  EXPECT_DOUBLE_EQ(w.tthr_s, 20);
  EXPECT_DOUBLE_EQ(w.tcoa_s, 5);
  EXPECT_DOUBLE_EQ(a.levels[0].alerting_time_s, 40);
  EXPECT_DOUBLE_EQ(a.levels[0].early_alerting_time_s, 60);
  EXPECT_EQ(a.levels[1].volume, core::WellClearVolume::cylinder(304.8, 60.96));
  EXPECT_DOUBLE_EQ(a.levels[1].early_alerting_time_s, 20);  // none given: the alerting time
  // No level has the corrective region (NEAR by default): the loss volume is the most severe level's.
  EXPECT_EQ(o.well_clear, a.levels[1].volume);
  ASSERT_EQ(o.warnings.size(), 1u);
  EXPECT_EQ(o.warnings[0], p.string() + ": 1 DAIDALUS key does not map onto deconflict's settings and is not used: "
                                        "Spare_alert_1_alerting_time");
  // A detector we do not have is refused by its key.
  std::string other = kAlerterConf;
  other.replace(other.find("ACCoRD.CDCylinder"), 17, "ACCoRD.WCV_TEP");
  DaaOptions q;
  const ScenarioError e = settingsErrorOf("tep.conf", other, q);
  EXPECT_EQ(e.key(), "Ours_load_core_detection_det_2");
  EXPECT_EQ(e.line(), 20);
  EXPECT_EQ(q.alerting, core::AlertingParams::do365b());
}

TEST(DaaConf, VerticalRateAndAccelerationBecomeAnglesAtTheOwnshipsSpeed) {
  // The .daa ownship flies at 100 kn = 51.444 m/s: 1000 fpm = 5.08 m/s is a climb of asin(5.08 / 51.444).
  DaaOptions o;
  loadDaaSettings(writeFile("ours.conf", kConf), o);
  const std::string daa =
      "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [knot] [knot] [m/s] [s]\n"
      "Own, 0, 0, 1000, 0, 100, 0, 0\nOther, 0, 5000, 1000, 0, -100, 0, 0\n"
      "Own, 0, 51.444, 1000, 0, 100, 0, 1\nOther, 0, 4948.556, 1000, 0, -100, 0, 1\n";
  const sim::Scenario s = loadDaa(writeFile("x.daa", daa), o).scenario;
  const double v = 100.0 * 1852.0 / 3600.0;
  EXPECT_DOUBLE_EQ(s.limits.climb_max_rad, std::asin(1000.0 * 0.3048 / 60.0 / v));
  EXPECT_DOUBLE_EQ(s.limits.dive_max_rad, s.limits.climb_max_rad);
  EXPECT_DOUBLE_EQ(s.limits.elevation_rate_max_rad_s, 0.25 * 9.80665 / v);
  EXPECT_DOUBLE_EQ(s.guidance.avoidance.climb_max_rad, s.limits.climb_max_rad);  // guidance follows the limits
}

TEST(DaaConf, BadValuesNameTheLineAndKeyAndLeaveTheOptionsAlone) {
  const auto expectError = [](const std::string& text, int line, const std::string& key, const std::string& what) {
    DaaOptions o;
    const fs::path p = writeFile("bad.conf", text);
    try {
      loadDaaSettings(p, o);
      ADD_FAILURE() << "no error for " << text;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.line(), line);
      EXPECT_EQ(e.key(), key);
      EXPECT_EQ(std::string(e.what()), p.string() + ":" + std::to_string(line) + ": " + key + ": " + what);
    }
    EXPECT_EQ(o.limits.turn_rate_max_rad_s, model::FixedWingLimits().turn_rate_max_rad_s);
    EXPECT_TRUE(o.warnings.empty());
  };
  expectError("turn_rate = 3 [deg/s]\nmax_hs = fast [knot]\n", 2, "max_hs", "not a finite number: 'fast [knot]'");
  expectError("turn_rate = 3 [furlong/s]\n", 1, "turn_rate", "unknown unit '[furlong/s]'");
  expectError("turn_rate = 3 [ft]\n", 1, "turn_rate", "unit '[ft]' is a length; the key needs an angular rate");
  expectError("turn_rate = -3 [deg/s]\n", 1, "turn_rate", "must be >= 0, got -3");
  expectError("turn_rate = 3 [deg/s]\nturn_rate = 4 [deg/s]\n", 2, "turn_rate", "given twice (also line 1)");
  expectError("turn_rate = 3 [deg/s]\nalerters: DWC\n", 2, "line", "expected 'key = value [unit]', got 'alerters: DWC'");
  // Values that read but break the limits (min above max) are refused with the model's rule.
  DaaOptions o;
  try {
    loadDaaSettings(writeFile("minmax.conf", "min_hs = 300 [knot]\nmax_hs = 200 [knot]\n"), o);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "max_hs");
    EXPECT_NE(std::string(e.what()).find("speed_min_mps"), std::string::npos) << e.what();
  }
}

TEST(DaaConf, AConfigurationIsToldFromAYamlByItsNameOrItsFirstLine) {
  EXPECT_TRUE(isDaidalusConfiguration(writeFile("a.conf", "lookahead_time = 1 [s]\n")));
  EXPECT_TRUE(isDaidalusConfiguration(writeFile("a.txt", "# DAIDALUS\nlookahead_time = 1 [s]\n")));
  EXPECT_FALSE(isDaidalusConfiguration(writeFile("a.yaml", "t_sam_s: 1\n")));
  EXPECT_FALSE(isDaidalusConfiguration(writeFile("b.txt", "t_sam_s: 1\n")));
}

TEST(DaaConf, ParameterLinesAtTheTopOfADaaAreReadTheSameWay) {
  const std::string daa =
      "turn_rate = 4.0 [deg/s]\n"
      "ca_factor = 0.2\n"
      "NAME sx sy sz vx vy vz time heading airspeed alerter\n"
      "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s] [deg] [m/s] [none]\n"
      "Own, 0, 0, 1000, 0, 50, 0, 0, 0, 50, 1\nOther, 0, 5000, 1000, 0, -50, 0, 0, 180, 50, 1\n"
      "Own, 0, 50, 1000, 0, 50, 0, 1, 0, 50, 1\nOther, 0, 4950, 1000, 0, -50, 0, 1, 180, 50, 1\n";
  DaaOptions o;  // (writeFile empties its directory: the settings first)
  loadDaaSettings(writeFile("ours.conf", kConf), o);
  const fs::path p = writeFile("params.daa", daa);
  const LoadedScenario loaded = loadDaa(p);
  EXPECT_DOUBLE_EQ(loaded.scenario.limits.turn_rate_max_rad_s, degToRad(4.0));
  EXPECT_EQ(loaded.warnings,
            (std::vector<std::string>{
                p.string() + ": 1 DAIDALUS key does not map onto deconflict's settings and is not used: ca_factor",
                p.string() + ": columns not used: alerter"}));
  // The file's parameters go over the settings' (as DaidalusFileWalker sets them at every state).
  const LoadedScenario both = loadDaa(p, o);
  EXPECT_DOUBLE_EQ(both.scenario.limits.turn_rate_max_rad_s, degToRad(4.0));
  EXPECT_EQ(both.warnings.size(), 3u);  // the settings' line, then the file's two
}

TEST(DaaConf, ExportedConfReadsBackToTheRunsAlertingAndLimits) {
  // A run monitored with our alerter, exported as a .conf and read back: the same levels, times and limits.
  DaaOptions o;
  loadDaaSettings(writeFile("alerter.conf", kAlerterConf), o);
  o.limits.turn_rate_max_rad_s = degToRad(7.5);
  const std::string daa =
      "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n"
      "Own, 0, 0, 1000, 50, 0, 0, 0\nOther, 6000, 0, 1000, -50, 0, 0, 0\n"
      "Own, 2000, 0, 1000, 50, 0, 0, 40\nOther, 4000, 0, 1000, -50, 0, 0, 40\n";
  const LoadedScenario loaded = loadDaa(writeFile("x.daa", daa), o);
  const fs::path dir = tempDir("run");
  (void)runScenario(loaded, "none", dir);
  const fs::path conf = writeDaaConf(dir, dir / "out" / "run.conf");
  DaaOptions back;
  loadDaaSettings(conf, back);
  // Every key maps back, the levels' regions and corrective_region too: they give the loss volume back.
  EXPECT_EQ(back.warnings, std::vector<std::string>{});
  EXPECT_EQ(loaded.scenario.well_clear, core::WellClearVolume::cylinder(304.8, 60.96));
  EXPECT_EQ(back.well_clear, loaded.scenario.well_clear);
  const core::AlertingParams& a = back.alerting;
  const core::AlertingParams& b = loaded.scenario.alerting;
  ASSERT_EQ(a.level_count, b.level_count);
  EXPECT_EQ(a.m, b.m);
  EXPECT_EQ(a.n, b.n);
  EXPECT_DOUBLE_EQ(a.lookahead_s, b.lookahead_s);
  EXPECT_DOUBLE_EQ(back.guidance.avoidance.lookahead_s, 90.0);
  for (int k = 0; k < a.level_count; ++k) {
    const auto& x = a.levels[static_cast<std::size_t>(k)];
    const auto& y = b.levels[static_cast<std::size_t>(k)];
    EXPECT_EQ(x.volume.kind, y.volume.kind);
    for (const auto& [u, v] : {std::pair{x.volume.dmod_m, y.volume.dmod_m}, std::pair{x.volume.zthr_m, y.volume.zthr_m},
                               std::pair{x.volume.dthr_m, y.volume.dthr_m}, std::pair{x.volume.tthr_s, y.volume.tthr_s},
                               std::pair{x.alerting_time_s, y.alerting_time_s},
                               std::pair{x.early_alerting_time_s, y.early_alerting_time_s}})
      EXPECT_NEAR(u, v, 1e-9) << "level " << k + 1;
  }
  EXPECT_NEAR(back.limits.turn_rate_max_rad_s, degToRad(7.5), 1e-9);
  // And the .daa export opens with the volumes as comments.
  const fs::path exported = writeDaa(dir, dir / "out" / "run.daa");
  std::ifstream in(exported);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# well clear (loss of separation): cylinder dthr_m 304.8 zthr_m 60.96\n"), std::string::npos) << text.substr(0, 600);
  EXPECT_NE(text.find("# alert level 1: do365 dmod_m 926 hmd_m 926 zthr_m 152.4 tthr_s 20 tcoa_s 5, alerting 40 s, early 60 s"), std::string::npos)
      << text.substr(0, 600);
  EXPECT_NE(text.find("# alert level 2: cylinder dthr_m 304.8 zthr_m 60.96"), std::string::npos);
}

// The loss volume of a .conf is its first alerter's corrective level's (DAIDALUS's well clear): the first level whose
// region is corrective_region, NEAR by default. The old reader left the loss volume the sphere and warned about the
// regions.
TEST(DaaConf, TheCorrectiveLevelsVolumeIsTheLossVolume) {
  const std::string conf =
      "alerters = Ours\n"                                        // line 1
      "corrective_region = MID\n"                                // line 2
      "Ours_alert_1_region = NONE\n"
      "Ours_alert_1_alerting_time = 55 [s]\n"
      "Ours_alert_1_detector = det_1\n"
      "Ours_det_1_WCV_DTHR = 1.0 [nmi]\n"
      "Ours_det_1_WCV_ZTHR = 700 [ft]\n"
      "Ours_alert_2_region = MID\n"                              // line 8
      "Ours_alert_2_alerting_time = 45 [s]\n"
      "Ours_alert_2_detector = det_2\n"
      "Ours_det_2_WCV_DTHR = 4000 [ft]\n"
      "Ours_det_2_WCV_ZTHR = 400 [ft]\n"
      "Ours_det_2_WCV_TTHR = 30 [s]\n"
      "Ours_alert_3_region = NEAR\n"
      "Ours_alert_3_alerting_time = 25 [s]\n"
      "Ours_alert_3_detector = det_3\n"
      "Ours_det_3_D = 2000 [ft]\n"
      "Ours_det_3_H = 300 [ft]\n"
      "Ours_load_core_detection_det_3 = gov.nasa.larcfm.ACCoRD.CDCylinder\n"
      "horizontal_nmac = 600 [ft]\n"
      "vertical_nmac = 120 [ft]\n";
  DaaOptions o;
  const fs::path p = writeFile("corrective.conf", conf);
  loadDaaSettings(p, o);
  EXPECT_EQ(o.warnings, std::vector<std::string>{});
  // WCV_TAUMOD (the default detector) is do365 with one DTHR for DMOD and HMD; left-out keys take DAIDALUS's
  // (DO-365's) values: TCOA 0 s here.
  core::WellClearVolume mid = core::WellClearVolume::do365();
  mid.dmod_m = mid.hmd_m = 4000 * 0.3048;
  mid.zthr_m = 400 * 0.3048;
  mid.tthr_s = 30;
  EXPECT_EQ(o.well_clear, mid);
  EXPECT_EQ(o.alerting.levels[1].volume, mid);
  EXPECT_EQ(o.nmac, core::WellClearVolume::cylinder(600 * 0.3048, 120 * 0.3048));
  // Without corrective_region: NEAR, the third level's cylinder (only distance thresholds: D, H).
  std::string near = conf;
  near.replace(near.find("corrective_region = MID"), 23, "# corrective_region   ");
  DaaOptions q;
  loadDaaSettings(writeFile("near.conf", near), q);
  EXPECT_EQ(q.well_clear, core::WellClearVolume::cylinder(2000 * 0.3048, 300 * 0.3048));
  // A region DAIDALUS does not have is refused by its line and key, and nothing is set.
  std::string bad = conf;
  bad.replace(bad.find("Ours_alert_2_region = MID"), 25, "Ours_alert_2_region = MIDDLE");
  DaaOptions r;
  const ScenarioError e = settingsErrorOf("bad.conf", bad, r);
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.key(), "Ours_alert_2_region");
  EXPECT_NE(std::string(e.what()).find("expected a region NONE, FAR, MID or NEAR, got 'MIDDLE'"), std::string::npos) << e.what();
  EXPECT_EQ(r.well_clear, core::WellClearVolume{});
  EXPECT_EQ(r.alerting, core::AlertingParams::do365b());
}

// The parameter lines of a .daa are read by the same reader: an alerter there sets the flight's loss volume.
TEST(DaaConf, AnAlerterAtTheTopOfADaaSetsTheFlightsLossVolume) {
  const std::string daa =
      "alerters = A\nA_alert_1_alerting_time = 30 [s]\nA_alert_1_detector = det_1\n"
      "A_det_1_D = 1500 [ft]\nA_det_1_H = 250 [ft]\nA_load_core_detection_det_1 = gov.nasa.larcfm.ACCoRD.CDCylinder\n"
      "vertical_nmac = 150 [ft]\nstep_hs = 5 [knot]\n"
      "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n"
      "Own, 0, 0, 1000, 50, 0, 0, 0\nOther, 6000, 0, 1000, -50, 0, 0, 0\n"
      "Own, 2000, 0, 1000, 50, 0, 0, 40\nOther, 4000, 0, 1000, -50, 0, 0, 40\n";
  const fs::path p = writeFile("alerter.daa", daa);
  const LoadedScenario loaded = loadDaa(p);
  EXPECT_EQ(loaded.scenario.well_clear, core::WellClearVolume::cylinder(1500 * 0.3048, 250 * 0.3048));
  EXPECT_EQ(loaded.scenario.nmac, core::WellClearVolume::cylinder(500 * 0.3048, 150 * 0.3048));
  ASSERT_EQ(loaded.scenario.alerting.level_count, 1);
  EXPECT_EQ(loaded.warnings, std::vector<std::string>{p.string() + ": 1 DAIDALUS key does not map onto deconflict's "
                                                                   "settings and is not used: step_hs"});
}

// A settings YAML takes the scenario file's well_clear: and alerting: blocks, read by their one reader; the old one
// refused both keys.
TEST(DaaConf, ASettingsYamlTakesWellClearAndAlertingBlocks) {
  const std::string yaml =
      "t_sam_s: 1\n"
      "well_clear:\n"
      "  volume: cylinder\n"
      "  dthr_m: 600\n"
      "  zthr_m: 140\n"
      "  nmac: {dthr_m: 160, zthr_m: 40}\n"
      "alerting:\n"
      "  lookahead_s: 0\n"
      "  m: 2\n"
      "  n: 3\n"
      "  levels:\n"
      "    - {volume: cylinder, dthr_m: 900, zthr_m: 200, alerting_time_s: 40, early_alerting_time_s: 50}\n";
  DaaOptions o;
  loadDaaSettings(writeFile("s.yaml", yaml), o);
  EXPECT_EQ(o.well_clear, core::WellClearVolume::cylinder(600, 140));
  EXPECT_EQ(o.nmac, core::WellClearVolume::cylinder(160, 40));
  EXPECT_TRUE(std::isinf(o.alerting.lookahead_s));
  EXPECT_EQ(o.alerting.m, 2);
  EXPECT_EQ(o.alerting.n, 3);
  ASSERT_EQ(o.alerting.level_count, 1);
  EXPECT_EQ(o.alerting.levels[0].volume, core::WellClearVolume::cylinder(900, 200));
  EXPECT_DOUBLE_EQ(o.alerting.levels[0].early_alerting_time_s, 50);
  const std::string daa =
      "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n"
      "Own, 0, 0, 1000, 50, 0, 0, 0\nOther, 6000, 0, 1000, -50, 0, 0, 0\n"
      "Own, 2000, 0, 1000, 50, 0, 0, 40\nOther, 4000, 0, 1000, -50, 0, 0, 40\n";
  const sim::Scenario s = loadDaa(writeFile("x.daa", daa), o).scenario;
  EXPECT_EQ(s.well_clear, o.well_clear);
  EXPECT_EQ(s.nmac, o.nmac);
  EXPECT_EQ(s.alerting, o.alerting);
  // A bad key in the block names file, line and path, and leaves the options alone.
  DaaOptions q;
  const ScenarioError e = settingsErrorOf("bad.yaml", "well_clear:\n  volume: cylinder\n  dthr_m: 600\n  zthr_m: 140\n  tthr_s: 3\n", q);
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "well_clear.tthr_s");
  EXPECT_EQ(q.well_clear, core::WellClearVolume{});
}

}  // namespace
}  // namespace deconflict::io
