// The CLI's --bands: run writes bands.csv with its header (the trace and summary unchanged), decide answers the bands,
// and the stateful service refuses the flag, saying so.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace deconflict::cli_test {
namespace {

TEST(CliBands, RunWritesBandsCsvAndKeepsTheOtherFilesBytes) {
  const fs::path with = scratch("bands_with"), without = scratch("bands_without");
  const Output o = shell(kCli + " run " + kScenarios + "/case1.yaml --bands --out " + with.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("wrote " + with.string() + "/bands.csv"), std::string::npos) << o.text;
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case1.yaml --out " + without.string()).status, 0);
  EXPECT_EQ(fileText(with / "trace.csv"), fileText(without / "trace.csv"));
  EXPECT_EQ(fileText(with / "summary.json"), fileText(without / "summary.json"));
  EXPECT_FALSE(fs::exists(without / "bands.csv"));
  const std::string bands = fileText(with / "bands.csv");
  EXPECT_EQ(bands.substr(0, bands.find('\n')), "t_s,manoeuvre,dimension,lower,upper,unit,region");
  EXPECT_NE(bands.find(",kinematic,horizontal_direction,"), std::string::npos);
  EXPECT_NE(bands.find(",near"), std::string::npos);  // case 1 is a conflict
}

TEST(CliBands, DecideAnswersBandsOnlyWithTheFlagAndOnlyStateless) {
  const std::string line =
      R"('{"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b","position_m":[3000,50,0],"velocity_mps":[-50,0,0]}]}')";
  const Output with = shell("echo " + line + " | " + kCli + " decide --bands");
  ASSERT_EQ(with.status, 0) << with.text;
  const nlohmann::json j = nlohmann::json::parse(with.text);
  EXPECT_TRUE(j.contains("bands"));
  EXPECT_TRUE(j.contains("kinematic_bands"));
  const Output without = shell("echo " + line + " | " + kCli + " decide");
  EXPECT_FALSE(nlohmann::json::parse(without.text).contains("bands"));
  const Output refused = shell("echo " + line + " | " + kCli + " decide --bands --strategy es-robust");
  EXPECT_NE(refused.status, 0);
  EXPECT_EQ(refused.text, "deconflict: --bands: only with --strategy es (a stateless line)\n");
}

}  // namespace
}  // namespace deconflict::cli_test
