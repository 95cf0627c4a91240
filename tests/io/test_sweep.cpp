// `deconflict sweep`'s options opened as a sweep (io::openSweep): a resumed sweep refuses each given option that
// disagrees with its directory, with the exact message the command prints, and a new one's spec is built from them.
#include <deconflict/io/sweep.hpp>

#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/world.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::io {
namespace {

namespace fs = std::filesystem;

const std::string kModels = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters";

// A sweep interrupted before its first block (seed 5, 3 encounters, es and none), as SweepDirectory leaves it.
fs::path interruptedSweep(const std::string& name, const std::string& sensing_override) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_sweep_options" / name;
  fs::remove_all(dir);
  eval::SweepSpec spec;
  spec.model_file = kModels + "/default.yaml";
  spec.model = loadEncounterModel(spec.model_file);
  if (!sensing_override.empty()) spec.model.sensing = sensingPresetOrThrow(sensing_override);
  spec.sensing_override = sensing_override;
  spec.seed = 5;
  spec.encounters = 3;
  spec.strategies = {"es", "none"};
  (void)SweepDirectory::create(spec, dir);
  return dir;
}

SweepOptions resumeOf(const fs::path& dir) {
  SweepOptions o;
  o.resume = dir.string();
  return o;
}

// What openSweep threw; empty when it opened the sweep (which every caller here expects it not to).
std::string refusal(const SweepOptions& o) {
  try {
    (void)openSweep(o, false);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

std::string disagreement(const fs::path& dir, const std::string& option_value, const std::string& recorded) {
  return std::string("sweep --resume ")
      .append(dir.string())
      .append(": ")
      .append(option_value)
      .append(" disagrees with the sweep's ")
      .append(recorded)
      .append(" (options may be left out: the directory has them)");
}

TEST(SweepResume, EachGivenOptionThatDisagreesIsRefusedWithItsValueAndTheRecordedOne) {
  const fs::path dir = interruptedSweep("disagree", "");
  SweepOptions o = resumeOf(dir);
  o.encounters = 4;
  o.given_encounters = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--encounters 4", "3"));
  o = resumeOf(dir);
  o.seed = 6;
  o.given_seed = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--seed 6", "5"));
  o = resumeOf(dir);
  o.strategy = "none,es";  // the same names in another order fly another sweep
  o.given_strategy = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--strategy none,es", "es,none"));
  o = resumeOf(dir);
  o.model = kModels + "/harsh.yaml";
  o.given_model = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--model " + o.model, "model (" + dir.string() + "/encounter_model.yaml)"));
  o = resumeOf(dir);
  o.sensing = "radar";
  EXPECT_EQ(refusal(o), disagreement(dir, "--sensing radar", "sensing (the model's)"));
  o = resumeOf(dir);
  o.out = (dir / "elsewhere").string();
  o.given_out = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--out " + o.out, "directory"));
}

TEST(SweepResume, TheFirstDisagreementInOptionOrderIsTheOneNamed) {
  const fs::path dir = interruptedSweep("first", "");
  SweepOptions o = resumeOf(dir);
  o.seed = 6;
  o.encounters = 4;
  o.given_seed = o.given_encounters = true;
  EXPECT_EQ(refusal(o), disagreement(dir, "--encounters 4", "3"));
}

TEST(SweepResume, ARecordedSensingPresetIsNamedAndAgreesWithItself) {
  const fs::path dir = interruptedSweep("sensing", "adsb-good");
  SweepOptions o = resumeOf(dir);
  o.sensing = "radar";
  EXPECT_EQ(refusal(o), disagreement(dir, "--sensing radar", "sensing (adsb-good)"));
  o.sensing = "adsb-good";
  EXPECT_EQ(openSweep(o, false).spec.sensing_override, "adsb-good");
}

TEST(SweepResume, AgreeingOrUngivenOptionsOpenItWithTheDirectorysSettings) {
  const fs::path dir = interruptedSweep("agree", "");
  SweepOptions o = resumeOf(dir);
  o.seed = 9;  // not given: the directory's seed is flown
  o.encounters = 3;
  o.given_encounters = true;
  o.strategy = "es,,none";  // names compared, empty ones skipped
  o.given_strategy = true;
  o.model = kModels + "/default.yaml";
  o.given_model = true;
  o.out = (dir / ".").string();  // the same directory spelt otherwise
  o.given_out = true;
  const OpenedSweep opened = openSweep(o, false);
  EXPECT_EQ(opened.spec.seed, 5u);
  EXPECT_EQ(opened.spec.encounters, 3u);
  EXPECT_EQ(opened.spec.strategies, (std::vector<std::string>{"es", "none"}));
  EXPECT_EQ(opened.done, 0u);
  EXPECT_FALSE(opened.files.has_value());
  const OpenedSweep written = openSweep(resumeOf(dir), true);
  ASSERT_TRUE(written.files.has_value());
  EXPECT_EQ(written.files->done(), 0u);
}

TEST(SweepOpen, ANewSweepTakesTheSensingPresetInPlaceOfTheModelsAndSkipsEmptyNames) {
  SweepOptions o;
  o.model = kModels + "/default.yaml";
  o.sensing = "adsb-poor";
  o.strategy = ",es,,none";
  o.seed = 7;
  o.encounters = 11;
  const OpenedSweep opened = openSweep(o, false);
  EXPECT_EQ(opened.spec.model_file, o.model);
  EXPECT_EQ(opened.spec.sensing_override, "adsb-poor");
  EXPECT_EQ(opened.spec.model.sensing, sensingPresetOrThrow("adsb-poor"));
  EXPECT_NE(loadEncounterModel(o.model).sensing, opened.spec.model.sensing);  // else the test shows nothing
  EXPECT_EQ(opened.spec.strategies, (std::vector<std::string>{"es", "none"}));
  EXPECT_EQ(opened.spec.seed, 7u);
  EXPECT_EQ(opened.spec.encounters, 11u);
}

TEST(SweepOpen, ABadStrategyNameFailsBeforeTheDirectoryIsTouched) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_sweep_options" / "bad-strategy";
  fs::remove_all(dir);
  SweepOptions o;
  o.model = kModels + "/default.yaml";
  o.strategy = "es,no-such-strategy";
  o.out = dir.string();
  EXPECT_THROW((void)openSweep(o, true), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir));
}

// Without --model, sweep and degrade fly the repository's default model, found from the working directory (the
// tests run in the build tree, inside the repository) as findScenarioFile finds files.
TEST(SweepOpen, WithoutAModelTheDefaultOneIsFound) {
  EXPECT_EQ(encounterModelFileOrDefault("given.yaml"), "given.yaml");
  const fs::path found = encounterModelFileOrDefault("");
  EXPECT_EQ(found.filename(), "default.yaml");
  EXPECT_EQ(fs::canonical(found), fs::canonical(kModels + "/default.yaml"));
  SweepOptions o;
  EXPECT_EQ(fs::canonical(openSweep(o, false).spec.model_file), fs::canonical(found));
}

}  // namespace
}  // namespace deconflict::io
