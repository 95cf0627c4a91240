#pragma once
/// @file degrade.hpp
/// Safety as the world gets harder (docs/safety.md, "As the world gets harder"): the same encounters of one model
/// and seed flown at each of a list of levels (sensing, wind, the airframe's lags), per strategy, with the
/// loss-of-separation rate and its Wilson interval. The runs are eval::runSweep's; the files are io's and report's.

#include <deconflict/encounters/generator.hpp>
#include <deconflict/eval/statistics.hpp>
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/sensing.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::eval {

/// One level: what replaces the model's sensing, wind and limits.
struct DegradeLevel {
  std::string name;  ///< e.g. the sensing preset's name
  sim::Sensing sensing;
  sim::Wind wind;
  model::FixedWingLimits limits;
};

struct DegradeSpec {
  std::string model_file;            ///< as given (written into the outputs)
  encounters::EncounterModel model;  ///< the encounters; each level replaces its sensing, wind and limits
  std::uint64_t seed = 1;
  std::uint64_t encounters = 0;
  std::vector<std::string> strategies;
  std::vector<DegradeLevel> levels;
  /// `degrade --strategy-param`: over the model's strategy_params at every level (SweepSpec::strategy_params).
  sim::StrategyParams strategy_params;
};

/// One strategy at one level.
struct DegradeCell {
  std::size_t level = 0;     ///< index into the spec's levels
  std::size_t strategy = 0;  ///< index into the spec's strategies
  std::uint64_t encounters = 0;
  std::uint64_t losses = 0;  ///< d_min < r_safe
  std::uint64_t near_collisions = 0;
  Interval loss_wilson95;
  double d_min_over_r_safe_p50 = 0.0;  ///< the sweep summary's depth figure: the well-clear ratio off the sphere
  std::optional<VersusNone> versus_none;  ///< against `none` at the same level, when it is among the strategies
};

struct DegradeResult {
  std::vector<DegradeCell> cells;  ///< by level, then strategy: those of levels [0, levels_done)
  std::size_t levels_done = 0;     ///< the spec's levels when complete; fewer when stopped
};

/// The spec's model at level i: its sensing, wind and limits replaced. Throws PreconditionError when the level does
/// not fit the model (a sensing validity shorter than the model's t_sam allows, ...).
encounters::EncounterModel levelModel(const DegradeSpec& spec, std::size_t level);

/// Flies encounters 0 .. N-1 at every level with every strategy (runSweep on `threads` threads; `progress` after
/// each block, with the level), each level's records reduced by summarizeSweep. Deterministic: the result depends on the spec alone. Throws std::invalid_argument
/// on a spec without levels or a bad sweep (checkSweepSpec), PreconditionError on a level that does not fit.
/// `done` holds the levels an interrupted run finished (its first levels_done levels' cells, as degrade.json
/// gives them back): they are kept, not flown again. `stop`, when set, stops after the current block of
/// encounters; the level it falls in is dropped (flown again on resume), so the result holds whole levels only.
DegradeResult runDegrade(const DegradeSpec& spec, int threads,
                         const std::function<void(std::size_t level, std::uint64_t done, std::uint64_t total)>& progress = {},
                         const std::atomic<bool>* stop = nullptr, DegradeResult done = {});

}  // namespace deconflict::eval
