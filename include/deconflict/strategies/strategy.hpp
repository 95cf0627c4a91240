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
#include <cstdint>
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
  /// This aircraft's number in the traffic (sim/traffic.hpp: equipped aircraft 0 .. E-1, then scripted ones; 0 for
  /// the single ownship), as a broadcast identity: the right-of-way rule's tie-break (core/right_of_way.hpp) compares
  /// it with the others', which it recovers from the ids it sees them under (core::trafficNumberOf).
  int aircraft_number = 0;
  /// Per-strategy overrides of parameter defaults: strategy name -> key -> value. An unknown key throws
  /// std::invalid_argument naming it.
  sim::StrategyParams strategy_params;
  /// What a real system knows about its own sensors: the nominal 1-sigma accuracy of the intruder reports and of
  /// its navigation, the reports' latency and update period (the scenario's sensing settings; all 0 with perfect
  /// sensing). ES and the baselines do not read it; they use each report as the state (docs/sensing.md section 3).
  sim::SensorAccuracy sensor_accuracy;
  /// The wind a real system would estimate: the constant part of the scenario's wind (the gusts are not known).
  Vec3 wind_estimate_mps = Vec3::Zero();
  /// The well-clear volume to keep (sim::Scenario::separationVolume). ES keeps the paper's sphere of r_safe for its
  /// own geometry whatever this is; es-robust's tube test checks it (robust::Planner::setVolume).
  core::WellClearVolume well_clear = core::WellClearVolume::sphere(556.0);
  /// For `clairvoyant` only (a bound, not deployable; no real strategy may read these): every intruder's true
  /// motion in scenario order, the length of the run it is scored over (0: unknown), and the true wind with the
  /// key of its gusts (sim::windField(wind_truth, wind_seed, horizon_s) is the flight's wind field).
  std::vector<sim::IntruderSpec> intruder_truth;
  double horizon_s = 0.0;
  sim::Wind wind_truth;
  std::uint64_t wind_seed = 0;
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
