#pragma once
/// @file pilot.hpp
/// What the flight engine flies: a pilot decides once per t_sam from one snapshot and says where its plan puts the
/// UAV. Every strategy is a pilot (strategies::Strategy adds its name, provenance and parameters); so is each
/// candidate future the clairvoyant bound flies in its head.

#include <deconflict/core/plan.hpp>
#include <deconflict/core/strategy_io.hpp>

namespace deconflict::sim {

class Pilot {
 public:
  virtual ~Pilot() = default;
  /// One decision. Must not allocate; throws PreconditionError on non-finite input.
  virtual core::StrategyOutput decide(const core::StrategyInput& input) = 0;
  /// Where the pilot believes the plan puts the UAV at time t (for path-deviation metrics and the trace).
  virtual core::PlanSample plannedAt(double t_s) const noexcept = 0;
  /// plannedAt(t_s).position_m, the same bits; a pilot overrides it where the position costs less than the sample
  /// (the observers of every node read only the position).
  virtual Vec3 plannedPositionAt(double t_s) const noexcept { return plannedAt(t_s).position_m; }
  /// A bound that is given the truth (the clairvoyant bound): the engine then passes the true states, whatever the
  /// flight's sensing. Every real strategy sees reports.
  virtual bool readsTruth() const noexcept { return false; }
};

}  // namespace deconflict::sim
