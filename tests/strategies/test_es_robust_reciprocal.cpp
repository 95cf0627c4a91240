// es-robust against es-robust: encounters of the default model flown with every aircraft equipped (sweep
// --equipage all) that es-robust lost before its set took an intruder's manoeuvre as one that may end or go on
// (docs/swarm.md section 8.2; docs/safety.md, "Every aircraft equipped").
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace deconflict::strategies {
namespace {

const std::string kSource = DECONFLICT_SOURCE_DIR;

// Seed 1 of scenarios/encounters/default.yaml: every one of these lost separation with every aircraft equipped
// (the ownship's d_min 0.23 to 1.00 r_safe; 1 to 3 intruders, all five motions among them), each aircraft's tube
// of the others kilometres wide within 25 s of the loss and, in 96 % of their decisions, without the straight line
// an intruder flies when it ends its turn. None is lost with the ownship alone equipped.
constexpr std::uint64_t kLostBefore[] = {45, 135, 139, 215, 222, 258, 278, 315, 351, 416, 485, 527, 663, 719, 1008, 1252};

TEST(EsRobustReciprocal, EncountersLostWithEveryAircraftEquippedAreKeptApart) {
  eval::SweepSpec spec;
  spec.model = io::loadEncounterModel(kSource + "/scenarios/encounters/default.yaml");
  spec.seed = 1;
  spec.encounters = 1;
  spec.strategies = {"es-robust"};
  spec.equipage = eval::Equipage::kAll;
  spec.with_own = true;
  for (const std::uint64_t index : kLostBefore) {
    std::vector<eval::SweepRecord> records;
    (void)eval::sweepEncounter(spec, index, records);
    ASSERT_EQ(records.size(), 1U);
    const eval::SweepRecord& r = records[0];
    EXPECT_FALSE(r.outcome.loss_of_separation) << "encounter " << index << ": d_min " << r.outcome.d_min_m << " m, r_safe "
                                               << r.r_safe_m << " m";
    EXPECT_EQ(r.equipped_pair_losses, 0U) << "encounter " << index << " of " << r.equipped_pairs << " pairs";
    EXPECT_FALSE(r.own_loss_of_separation) << "encounter " << index << " flown with the ownship alone equipped";
  }
}

}  // namespace
}  // namespace deconflict::strategies
