// Decimation of long traces for plotting: the samples that carry meaning (phase changes, the minimum distance,
// first and last) always survive, and the output never exceeds its budget.
#include "decimate.hpp"
#include "page_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <random>
#include <vector>

namespace deconflict::report {
namespace {

bool contains(const std::vector<std::size_t>& sorted, std::size_t i) {
  return std::binary_search(sorted.begin(), sorted.end(), i);
}

TEST(Decimate, ShortTraceKeepsEverySample) {
  const auto idx = decimateIndices(50, {}, {}, 3000);
  ASSERT_EQ(idx.size(), 50u);
  for (std::size_t i = 0; i < idx.size(); ++i) EXPECT_EQ(idx[i], i);
}

TEST(Decimate, EmptyTrace) { EXPECT_TRUE(decimateIndices(0, {}, {}, 3000).empty()); }

TEST(Decimate, LongTraceKeepsEndsAndRequiredWithinBudget) {
  const std::size_t n = 60001;  // a 600-s run at dt = 0.01 s
  const std::vector<std::size_t> must{12345, 12346, 40000, 59999};
  const auto idx = decimateIndices(n, must, {}, 3000);
  EXPECT_LE(idx.size(), 3000u);
  EXPECT_GE(idx.size(), 2900u);  // the budget is used, not wasted
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), n - 1);
  for (const auto i : must) EXPECT_TRUE(contains(idx, i)) << i;
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  EXPECT_EQ(std::adjacent_find(idx.begin(), idx.end()), idx.end());
}

TEST(Decimate, ChangesKeptWhenFewTakeAtMostHalfWhenChattering) {
  const std::size_t n = 60001;
  std::vector<std::size_t> few{100, 101, 30000, 30001};
  auto idx = decimateIndices(n, {}, few, 3000);
  for (const auto i : few) EXPECT_TRUE(contains(idx, i)) << i;

  std::vector<std::size_t> chatter;
  for (std::size_t k = 1000; k < 50000; k += 5) chatter.push_back(k);  // 9800 changes
  idx = decimateIndices(n, {}, chatter, 3000);
  EXPECT_LE(idx.size(), 3000u);
  // At least half of the budget is spread evenly over the whole run, so the sixth of the run after the changes
  // still gets about a sixth of that half.
  const auto after = std::count_if(idx.begin(), idx.end(), [](std::size_t i) { return i > 50000; });
  EXPECT_GE(after, 1500 * 10000 / 60000 * 9 / 10);
}

TEST(Decimate, RandomInputsRespectTheBound) {
  std::mt19937_64 rng(20261213);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = std::uniform_int_distribution<std::size_t>(0, 100000)(rng);
    const std::size_t budget = std::uniform_int_distribution<std::size_t>(2, 5000)(rng);
    std::vector<std::size_t> must, changes;
    const std::size_t n_must = std::uniform_int_distribution<std::size_t>(0, 20)(rng);
    const std::size_t n_changes = std::uniform_int_distribution<std::size_t>(0, 8000)(rng);
    std::uniform_int_distribution<std::size_t> any(0, n + 10);  // a few out of range on purpose
    for (std::size_t i = 0; i < n_must; ++i) must.push_back(any(rng));
    for (std::size_t i = 0; i < n_changes; ++i) changes.push_back(any(rng));
    const auto idx = decimateIndices(n, must, changes, budget);
    ASSERT_LE(idx.size(), std::max(budget, 2 + must.size())) << "trial " << trial;
    ASSERT_TRUE(std::is_sorted(idx.begin(), idx.end()));
    ASSERT_EQ(std::adjacent_find(idx.begin(), idx.end()), idx.end());
    if (n == 0) continue;
    ASSERT_LT(idx.back(), n);
    ASSERT_EQ(idx.front(), 0u);
    ASSERT_EQ(idx.back(), n - 1);
    for (const auto i : must)
      if (i < n) {
        ASSERT_TRUE(contains(idx, i)) << "trial " << trial << " must " << i;
      }
  }
}

// A synthetic ownship of a 600-s run with four phase changes and a chattering mode.
Track longOwnship(std::size_t n) {
  Track own;
  own.id.push_back('a');  // not = "a": GCC 12 warns falsely (-Wrestrict) on that once inlined
  for (std::size_t c = 0; c < kNumCols; ++c) own.col[c].assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) own.col[static_cast<std::size_t>(Col::t)][k] = 0.01 * static_cast<double>(k);
  for (std::size_t c = 0; c < kNumCats; ++c) own.cat[c].assign(n, 0);
  auto& phase = own.cat[static_cast<std::size_t>(Cat::phase)];
  auto& mode = own.cat[static_cast<std::size_t>(Cat::mode)];
  for (std::size_t k = 2001; k < 8000; ++k) phase[k] = 1;    // avoiding
  for (std::size_t k = 8000; k < 8777; ++k) phase[k] = 2;    // holding
  for (std::size_t k = 8777; k < 25003; ++k) phase[k] = 3;   // recovering
  for (std::size_t k = 2001; k < 8000; ++k) mode[k] = static_cast<std::uint8_t>(1 + (k / 100) % 3);
  return own;
}

TEST(Decimate, KeepsEveryPhaseChangeOfTheOwnship) {
  const Track own = longOwnship(60001);
  const auto phase_changes = phaseChangeIndices(own);
  ASSERT_EQ(phase_changes.size(), 8u);  // four changes, the sample before and the sample of each
  const auto idx = decimateIndices(own.size(), phase_changes, otherChangeIndices(own), 3000);
  EXPECT_LE(idx.size(), 3000u);
  for (const std::size_t k : {2000u, 2001u, 7999u, 8000u, 8776u, 8777u, 25002u, 25003u})
    EXPECT_TRUE(contains(idx, k)) << k;
}

TEST(Decimate, OtherChangesExcludePhaseChanges) {
  const Track own = longOwnship(60001);
  const auto other = otherChangeIndices(own);
  EXPECT_FALSE(other.empty());
  for (const auto k : other) EXPECT_TRUE(k >= 2001 && k < 8000) << k;
  EXPECT_FALSE(contains(other, 2000));
  EXPECT_FALSE(contains(other, 8000));
}

}  // namespace
}  // namespace deconflict::report
