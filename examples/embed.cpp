// Embedding deconflict: one decision from the core, then a whole encounter flown by the simulator with ES.
// Built and run under ctest (it exits non-zero if the conflict is not resolved).
#include <deconflict/embed.hpp>

#include <cstdio>
#include <string>
#include <vector>

int main() {
  using namespace deconflict;

  // 1. One stateless decision: a head-on intruder 3 km ahead, 50 m to the left.
  core::AvoidanceParams params;  // r_safe 556 m, c_r 0.01, auto mode
  const core::OwnshipState own{{0, 0, 100}, {50, 0, 0}};
  const std::vector<core::IntruderState> intruders = {{{3000, 50, 100}, {-50, 0, 0}}};
  std::vector<core::IntruderAssessment> assessments(intruders.size());
  std::vector<int> priority(intruders.size());
  const core::Decision d = core::decide(own, intruders, params, {}, assessments, priority);
  const Vec3 v = velocityFrom(own.velocity_mps.norm(), d.command.heading_rad, d.command.elevation_rad);
  const double miss = core::closestApproach(intruders[0].position_m - own.position_m, intruders[0].velocity_mps - v).miss_m;
  std::printf("decision: %s %s, heading %.3f deg, predicted miss %.6f m (A_t %.2f m)\n",
              std::string(core::toString(d.command.mode)).c_str(), std::string(core::toString(d.command.status)).c_str(),
              radToDeg(d.command.heading_rad), miss, params.alertThreshold());
  if (!d.conflict || d.command.status != core::Status::kOk || miss < params.alertThreshold() - 1e-6) return 1;

  // 2. The same encounter flown end to end by the fixed-wing model, the intruder accelerating unknown to ES.
  sim::Scenario s;
  s.name = "embedded";
  s.duration_s = 120;
  s.ownship.position_m = own.position_m;
  s.ownship.velocity_mps = own.velocity_mps;
  sim::IntruderSpec b;
  b.id = "b";
  b.motion.position_m = intruders[0].position_m;
  b.motion.velocity_mps = intruders[0].velocity_mps;
  b.motion.acceleration_mps2 = {0, -1, 0};
  s.intruders.push_back(b);
  s.guidance.avoidance = params;
  s.validate();
  auto es = strategies::makeStrategy("es", s);
  const sim::RunResult r = sim::simulate(s, *es);
  std::printf("flown: d_min %.2f m at %.2f s (r_safe %.0f m), loss of separation: %s\n", r.metrics.d_min_m,
              r.metrics.t_d_min_s, params.r_safe_m, r.metrics.loss_of_separation ? "yes" : "no");
  return r.metrics.loss_of_separation ? 1 : 0;
}
