#pragma once
/// @file strategy.hpp
/// The one interface every strategy (ES, es-robust, the baselines, the clairvoyant bound) sits behind
/// (docs/design.md section 8): a sim::Pilot the flight engine flies, with a name, a provenance and the parameters it
/// runs with. Once per t_sam a strategy sees the ownship state and the intruders' positions and velocities (never
/// accelerations) and returns desired heading, elevation and speed. The same fixed-wing model flies every strategy.

#include <deconflict/core/guidance.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/pilot.hpp>
#include <deconflict/sim/scenario.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace deconflict::strategies {

/// Where a strategy's equations come from: taken from a source, reconstructed where the source could not be read,
/// a bound (not deployable), our own design, or the user's (a strategy the caller brings, e.g. one written in
/// Python and flown through the bindings).
enum class Provenance { kPublished, kReconstructed, kBound, kOurs, kUser };
std::string_view toString(Provenance p) noexcept;

/// A strategy's parameters as (key, value) pairs in a fixed order, SI values, counts and flags typed.
using ParameterList = std::vector<std::pair<std::string, sim::ParameterValue>>;

/// What a strategy is built from: the ownship's plan, ES parameters (r_safe, c_r, t_sam, ...), the model limits
/// and how many intruders it will see at most (buffers are sized once).
struct StrategyContext {
  core::PlannedPath plan;
  core::GuidanceParams guidance;
  model::FixedWingLimits limits;
  std::size_t max_intruders = 0;
  /// Per-strategy overrides of parameter defaults: strategy name -> key -> value. An unknown key throws
  /// std::invalid_argument naming it.
  sim::StrategyParams strategy_params;
  /// For `clairvoyant` only (a bound, not deployable; no real strategy may read these): every intruder's true
  /// motion in scenario order, and the length of the run it is scored over (0: unknown).
  std::vector<sim::IntruderSpec> intruder_truth;
  double horizon_s = 0.0;
};

class Strategy : public sim::Pilot {
 public:
  virtual std::string_view name() const noexcept = 0;
  virtual Provenance provenance() const noexcept = 0;
  /// The parameters it runs with, derived values resolved (for summaries and compare outputs). Empty for
  /// strategies whose parameters are the scenario's avoidance block (`es`, `none`) or fixed (`clairvoyant`).
  virtual ParameterList parameters() const = 0;
};

}  // namespace deconflict::strategies
