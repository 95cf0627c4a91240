#include <deconflict/clairvoyant.hpp>
#include <deconflict/strategies.hpp>
#include <deconflict/strategies/baselines.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <stdexcept>
#include <string>

namespace deconflict::strategies {

namespace {
struct Entry {
  std::string_view name;
  std::unique_ptr<core::Strategy> (*make)(const StrategyContext&);
};

template <class T>
std::unique_ptr<core::Strategy> make(const StrategyContext& context) {
  return std::make_unique<T>(context);
}

// Display order. Baselines add their entries here.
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

std::vector<std::string_view> strategyNames() {
  std::vector<std::string_view> names;
  for (const Entry& e : kEntries) names.push_back(e.name);
  return names;
}

ParameterList strategyParameters(const core::Strategy& strategy) {
  if (const auto* s = dynamic_cast<const FftcStrategy*>(&strategy)) return s->params().list();
  if (const auto* s = dynamic_cast<const DapfStrategy*>(&strategy)) return s->params().list();
  if (const auto* s = dynamic_cast<const OrcaStrategy*>(&strategy)) return s->params().list();
  if (const auto* s = dynamic_cast<const MvpStrategy*>(&strategy)) return s->params().list();
  if (const auto* s = dynamic_cast<const EsRobustStrategy*>(&strategy)) return s->params().list();
  return {};
}

std::unique_ptr<core::Strategy> makeStrategy(std::string_view name, const StrategyContext& context) {
  for (const Entry& e : kEntries)
    if (e.name == name) return e.make(context);
  std::string known;
  for (const Entry& e : kEntries) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown strategy '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace deconflict::strategies
