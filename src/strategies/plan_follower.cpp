#include <deconflict/strategies/es.hpp>

namespace deconflict::strategies {

core::StrategyOutput PlanFollower::decide(const core::StrategyInput& input) {
  requireFinite("PlanFollower::decide", "t_s", input.t_s);
  // Aim at the planned angles one sample ahead: with the ideal response the UAV then flies the plan exactly.
  const core::PlanSample next = plan_.at(input.t_s + t_sam_s_);
  core::StrategyOutput out;
  out.heading_rad = next.heading_rad;
  out.elevation_rad = next.elevation_rad;
  out.speed_mps = input.airVelocity().norm();
  out.plan_time_s = input.t_s;
  return out;
}

}  // namespace deconflict::strategies
