#pragma once
// Shared builders for the strategy tests: a context with room for a few intruders and a straight plan.
#include <deconflict/strategies/baselines.hpp>
#include <deconflict/strategies/es.hpp>
#include <deconflict/strategies/registry.hpp>

#include <cmath>

namespace deconflict::strategies::testing {

inline StrategyContext context(const Vec3& p0 = Vec3::Zero(), const Vec3& v0 = Vec3(51.5, 0.0, 0.0),
                               std::size_t max_intruders = 3, double heading_rate = 0.0) {
  StrategyContext c;
  c.plan = core::PlannedPath(p0, v0, heading_rate);
  c.guidance.avoidance.r_safe_m = 556.0;
  c.guidance.avoidance.c_r = 0.01;
  c.guidance.t_sam_s = 1.0;
  c.max_intruders = max_intruders;
  return c;
}

inline core::StrategyInput input(double t, const Vec3& p, const Vec3& v, std::span<const core::IntruderState> b) {
  core::StrategyInput in;
  in.t_s = t;
  in.own.position_m = p;
  in.own.velocity_mps = v;
  in.intruders = b;
  return in;
}

inline bool finite(const core::StrategyOutput& o) {
  return std::isfinite(o.heading_rad) && std::isfinite(o.elevation_rad) && std::isfinite(o.speed_mps);
}

}  // namespace deconflict::strategies::testing
