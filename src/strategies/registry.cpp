#include <deconflict/strategies/baselines.hpp>
#include <deconflict/strategies/clairvoyant.hpp>
#include <deconflict/strategies/es.hpp>
#include <deconflict/strategies/es_robust.hpp>
#include <deconflict/strategies/registry.hpp>

#include <stdexcept>
#include <string>

namespace deconflict::strategies {

namespace {
struct Entry {
  std::string_view name;
  std::unique_ptr<Strategy> (*make)(const StrategyContext&);
};

template <class T>
std::unique_ptr<Strategy> make(const StrategyContext& context) {
  return std::make_unique<T>(context);
}

// Display order.
constexpr Entry kEntries[] = {
    {"es", &make<EsStrategy>},
    {"es-robust", &make<EsRobustStrategy>},
    {"fftc", &make<FftcStrategy>},
    {"dapf", &make<DapfStrategy>},
    {"orca", &make<OrcaStrategy>},
    {"mvp", &make<MvpStrategy>},
    {"none", &make<PlanFollower>},
    {"clairvoyant", &make<ClairvoyantStrategy>},
};
}  // namespace

std::string_view toString(Provenance p) noexcept {
  switch (p) {
    case Provenance::kPublished: return "published";
    case Provenance::kReconstructed: return "reconstructed";
    case Provenance::kOurs: return "ours";
    case Provenance::kBound: return "bound";
    case Provenance::kUser: return "user";
  }
  return "?";
}

std::vector<std::string_view> strategyNames() {
  std::vector<std::string_view> names;
  for (const Entry& e : kEntries) names.push_back(e.name);
  return names;
}

StrategyContext contextFor(const sim::Scenario& s) {
  StrategyContext c;
  c.plan = s.ownship.plan();
  c.guidance = s.guidance;
  c.limits = s.limits;
  c.max_intruders = s.intruders.size();
  c.strategy_params = s.strategy_params;
  c.sensor_accuracy = sim::nominalAccuracy(s.sensing);
  c.wind_estimate_mps = s.wind.velocity_mps;
  c.intruder_truth = s.intruders;
  c.horizon_s = s.duration_s;
  c.wind_truth = s.wind;
  c.wind_seed = s.seed;
  return c;
}

std::unique_ptr<Strategy> makeStrategy(std::string_view name, const StrategyContext& context) {
  for (const Entry& e : kEntries)
    if (e.name == name) return e.make(context);
  std::string known;
  for (const Entry& e : kEntries) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown strategy '" + std::string(name) + "' (known: " + known + ")");
}

std::unique_ptr<Strategy> makeStrategy(std::string_view name, const sim::Scenario& scenario) {
  return makeStrategy(name, contextFor(scenario));
}

}  // namespace deconflict::strategies
