// `deconflict compare` from the command line (issue 20): --strategy LIST, the printed parameters as they are, the
// HTML page beside compare.json, `report` of a compare directory, and Ctrl-C leaving what was flown.
#include "cli_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace deconflict::cli_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(CompareCli, StrategyListFliesThoseInThatOrderSpacesTrimmed) {
  const fs::path out = scratch("compare-list");
  const Output o = shell(kCli + " compare --no-cpu --strategy 'es-robust, es,none' --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const nlohmann::json c = jsonFile(out / "compare.json");
  std::vector<std::string> case7;
  for (const auto& r : c["case7"]) case7.push_back(r["strategy"]);
  EXPECT_EQ(case7, (std::vector<std::string>{"es-robust", "es", "none"}));
  EXPECT_EQ(c["grid"]["cells"].size(), 50u);  // 25 cells for each strategy that avoids
  ASSERT_EQ(c["grid"]["below_r_safe"].size(), 2u);
  EXPECT_EQ(c["grid"]["below_r_safe"][0]["strategy"], "es-robust");
  EXPECT_EQ(c["grid"]["below_r_safe"][1]["strategy"], "es");
  EXPECT_THAT(c["command"].get<std::string>(), HasSubstr("--strategy es-robust,es,none"));
  EXPECT_THAT(fileText(out / "compare.md"), HasSubstr("### es-robust (ours): 0 of 25 cells below r_safe"));
  EXPECT_THAT(fileText(out / "compare.md"), Not(HasSubstr("### fftc")));
  EXPECT_THAT(o.text, HasSubstr((out / "compare.html").string()));
}

TEST(CompareCli, StrategyListedTwiceOrUnknownIsRefusedBeforeAnythingIsWritten) {
  const fs::path out = scratch("compare-twice");
  Output o = shell(kCli + " compare --no-cpu --strategy es,none,es --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_THAT(o.text, HasSubstr("deconflict: --strategy: es is named twice"));
  EXPECT_FALSE(fs::exists(out / "compare.json"));
  o = shell(kCli + " compare --no-cpu --strategy es,bogus --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_THAT(o.text, HasSubstr("deconflict: --strategy es,bogus: unknown strategy 'bogus'"));
  EXPECT_FALSE(fs::exists(out));
}

// Counts and flags are printed as what they are, not as "150.0000" and "0.0000"; compare.json carries their types.
TEST(CompareCli, ParametersArePrintedAsTheyAre) {
  const fs::path out = scratch("compare-parameters");
  const Output o = shell(kCli + " compare --no-cpu --strategy es-robust,mvp,orca --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr(" max_evaluations = 150;"));
  EXPECT_THAT(o.text, HasSubstr(" heading_only = false; horizontal_only = true;"));
  EXPECT_THAT(o.text, HasSubstr(" max_neighbors = 1;"));
  EXPECT_THAT(o.text, HasSubstr(" resolution_factor = 1.05;"));
  EXPECT_THAT(o.text, Not(HasSubstr(".0000")));
  const nlohmann::json c = jsonFile(out / "compare.json");
  EXPECT_TRUE(c["parameters"]["mvp"]["heading_only"].is_boolean());
  EXPECT_TRUE(c["parameters"]["es-robust"]["max_evaluations"].is_number_integer());
  EXPECT_TRUE(c["parameters"]["es-robust"]["horizon_s"].is_number_float());
}

TEST(CompareCli, WritesItsPageAndReportOfItsDirectoryGivesThePage) {
  const fs::path out = scratch("compare-page");
  const Output o = shell(kCli + " compare --no-cpu --strategy es,none --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  const std::string page = fileText(out / "compare.html");
  EXPECT_THAT(page, HasSubstr("<title>deconflict compare: case 7, the speed grid and CPU per decision</title>"));
  EXPECT_THAT(page, HasSubstr("\"compare\":{"));
  const Output r = shell(kCli + " report " + out.string() + " -o " + (out / "again.html").string());
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_EQ(fileText(out / "again.html"), page);  // the same page, byte for byte
}

// Once exit 130 and nothing written. Interrupted once case 7 is flown by es: what was flown is written, whole, and
// every file and the last line say it is incomplete and what was done; run again, it flies it all, unmarked.
TEST(CompareCli, AnInterruptedCompareWritesWhatWasFlownAndSaysSo) {
  const fs::path out = scratch("compare-cut");
  const fs::path log = scratch("compare-cut.log");
  const std::string command = kCli + " compare --no-cpu --out " + out.string();
  const int status = interruptedWhen(command, log, "grep -q \"compare: case 7 es (1 of 7)\" " + log.string());
  const std::string text = fileText(log);
  ASSERT_EQ(status, 130) << text;
  const nlohmann::json c = jsonFile(out / "compare.json");
  ASSERT_FALSE(c["complete"].get<bool>());
  const nlohmann::json& done = c["done"];
  EXPECT_EQ(done["of"], (nlohmann::json{"es", "es-robust", "fftc", "dapf", "orca", "mvp", "none"}));
  // Whole pieces only: each case 7 row and each strategy's 25 cells, and the lists say which.
  ASSERT_GE(done["case7"].size(), 1u);
  ASSERT_EQ(c["case7"].size(), done["case7"].size());
  for (std::size_t i = 0; i < c["case7"].size(); ++i) EXPECT_EQ(c["case7"][i]["strategy"], done["of"][i]);
  ASSERT_LT(done["grid"].size(), 6u);  // mvp's grid, the last piece, is not flown
  EXPECT_EQ(c["grid"]["cells"].size(), 25 * done["grid"].size());
  EXPECT_EQ(c["grid"]["below_r_safe"].size(), done["grid"].size());
  EXPECT_EQ(c["grid"].contains("no_avoidance_d_min_m"), done["no_avoidance_grid"].get<bool>());
  const std::string what = c["incomplete"].get<std::string>();
  EXPECT_THAT(what, HasSubstr("case 7 flown for " + std::to_string(done["case7"].size()) + " of 7 strategies (es"));
  EXPECT_THAT(fileText(out / "compare.md"), HasSubstr("**Incomplete**: interrupted; " + what + ". "));
  const std::string title = "<title>deconflict compare: case 7, the speed grid and CPU per decision";
  // (find, not HasSubstr: a failure would print the whole page, Plotly included)
  EXPECT_NE(fileText(out / "compare.html").find(title + " (INCOMPLETE: " + what + ")</title>"), std::string::npos) << what;
  EXPECT_THAT(text, HasSubstr("compare interrupted by SIGINT: " + what + "; " + out.string() + " holds what was done"));
  // Its page again from the directory, byte for byte; then the whole comparison, no mark left.
  const Output r = shell(kCli + " report " + out.string() + " -o " + (out / "again.html").string());
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_EQ(fileText(out / "again.html"), fileText(out / "compare.html"));
  const Output again = shell(command);
  ASSERT_EQ(again.status, 0) << again.text;
  const nlohmann::json whole = jsonFile(out / "compare.json");
  EXPECT_FALSE(whole.contains("complete"));
  EXPECT_FALSE(whole.contains("done"));
  EXPECT_EQ(whole["case7"].size(), 7u);
  EXPECT_EQ(whole["grid"]["cells"].size(), 150u);
  EXPECT_THAT(fileText(out / "compare.md"), Not(HasSubstr("Incomplete")));
  EXPECT_NE(fileText(out / "compare.html").find(title + "</title>"), std::string::npos);
}

}  // namespace
}  // namespace deconflict::cli_test
