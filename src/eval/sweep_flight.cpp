// The sweep's flight of one encounter: sim::simulate under the sweep's policy, reduced to plain data.
#include <deconflict/eval/sweep.hpp>

#include <limits>
#include <string>

namespace deconflict::eval {

sim::IntegrationPolicy sweepPolicy(const sim::Scenario& scenario) {
  return sim::IntegrationPolicy::perSample(scenario.t_sam_s, scenario.limits);
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot) {
  return flyEncounter(scenario, pilot, sweepPolicy(scenario));
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy) {
  scenario.validate();
  return flyEncounter(scenario, pilot, policy, scenario.windField());
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy,
                     const model::WindField& wind) {
  const std::size_t n = scenario.intruders.size();
  if (n > encounters::kMaxIntruders) {
    detail::throwPrecondition("eval::flyEncounter", "intruders = " + std::to_string(n) + " exceeds kMaxIntruders = " +
                                                        std::to_string(encounters::kMaxIntruders));
  }
  // The same flight and observers as `run`: `run --integration sweep` gives this outcome bit for bit.
  return outcomeOf(sim::simulate(scenario, pilot, nullptr, policy, wind).metrics);
}

Outcome outcomeOf(const sim::RunMetrics& m) {
  Outcome o;
  o.d_min_m = m.d_min_m;
  o.t_d_min_s = m.t_d_min_s;
  o.d_min_intruder = m.d_min_intruder;
  o.loss_of_separation = m.loss_of_separation;
  o.volume = m.volume;
  o.well_clear_ratio = m.well_clear_ratio;
  o.nmac = m.nmac;
  o.phase_at_d_min = m.phase_at_d_min;
  o.cost = m.cost;
  o.intruder_d_min_m.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m.intruder_d_min_m.size() && i < encounters::kMaxIntruders; ++i)
    o.intruder_d_min_m[i] = m.intruder_d_min_m[i];
  for (std::size_t i = 0; i < m.intruder_loss.size() && i < encounters::kMaxIntruders; ++i)
    o.intruder_loss[i] = m.intruder_loss[i] != 0;
  return o;
}

}  // namespace deconflict::eval
