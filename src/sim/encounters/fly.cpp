// The sweep's flight of one encounter: sim::simulate under the sweep's policy, reduced to plain data.
#include <deconflict/encounters.hpp>

#include <limits>
#include <string>

namespace deconflict::encounters {

sim::IntegrationPolicy sweepPolicy(const sim::Scenario& scenario) {
  return sim::IntegrationPolicy::perSample(scenario.t_sam_s, scenario.limits);
}

Outcome fly(const sim::Scenario& scenario, core::Strategy& strategy) {
  return fly(scenario, strategy, sweepPolicy(scenario));
}

Outcome fly(const sim::Scenario& scenario, core::Strategy& strategy, const sim::IntegrationPolicy& policy) {
  const std::size_t n = scenario.intruders.size();
  if (n > kMaxIntruders) {
    detail::throwPrecondition("encounters::fly", "intruders = " + std::to_string(n) + " exceeds kMaxIntruders = " +
                                                     std::to_string(kMaxIntruders));
  }
  // The same flight and observers as `run`: `run --integration sweep` gives this outcome bit for bit.
  return outcomeOf(sim::simulate(scenario, strategy, nullptr, policy).metrics);
}

Outcome outcomeOf(const sim::RunMetrics& m) {
  Outcome o;
  o.d_min_m = m.d_min_m;
  o.t_d_min_s = m.t_d_min_s;
  o.d_min_intruder = m.d_min_intruder;
  o.loss_of_separation = m.loss_of_separation;
  o.phase_at_d_min = m.phase_at_d_min;
  o.cost = m.cost;
  o.intruder_d_min_m.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m.intruder_d_min_m.size() && i < kMaxIntruders; ++i) o.intruder_d_min_m[i] = m.intruder_d_min_m[i];
  return o;
}

}  // namespace deconflict::encounters
