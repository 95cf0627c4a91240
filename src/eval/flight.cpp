// A scenario flown the way `run` flies it: with its strategy, and with `none` for the no-avoidance reference.
#include <deconflict/eval/flight.hpp>

#include <deconflict/strategies/registry.hpp>

namespace deconflict::eval {

ScenarioRun flyScenario(const sim::Scenario& scenario, strategies::Strategy& strategy, sim::TraceSink* sink,
                        const sim::IntegrationPolicy& policy, std::span<sim::Observer* const> extra) {
  auto none = strategies::makeStrategy("none", scenario);
  ScenarioRun out;
  out.strategy = std::string(strategy.name());
  out.provenance = strategy.provenance();
  out.run = sim::simulate(scenario, strategy, sink, policy, extra);
  out.parameters = strategy.parameters();
  out.no_avoidance = sim::simulate(scenario, *none, nullptr, policy);
  return out;
}

ScenarioRun flyScenario(const sim::Scenario& scenario, strategies::Strategy& strategy, sim::TraceSink* sink) {
  scenario.validate();
  return flyScenario(scenario, strategy, sink, scenario.fixedStepPolicy());
}

}  // namespace deconflict::eval
