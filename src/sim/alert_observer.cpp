// The alert monitor (include/deconflict/sim/alert_observer.hpp).
#include <deconflict/sim/alert_observer.hpp>

#include <algorithm>

namespace deconflict::sim {

AlertObserver::AlertObserver(const core::AlertingParams& params, std::size_t intruders)
    : params_(params), filters_(intruders), in_force_(intruders), raw_shown_(intruders), raw_(intruders, kNotShown) {
  params_.validate();
}

void AlertObserver::onDecision(const DecisionView& d) {
  const core::StrategyInput& input = *d.input;
  const std::span<const core::IntruderState> shown = input.intruders;
  // Reports carry the scenario index as their id; an aircraft not shown is not traffic now (the header says what
  // that means for its window).
  std::fill(raw_.begin(), raw_.end(), kNotShown);
  const std::size_t count = std::min(shown.size(), raw_shown_.size());
  for (std::size_t k = 0; k < count; ++k) {
    const int id = shown[k].id;
    in_force_[k] = id >= 0 && static_cast<std::size_t>(id) < filters_.size() ? filters_[static_cast<std::size_t>(id)].level() : 0;
  }
  (void)core::rawAlertLevels(params_, input.own, shown.first(count), std::span<const int>(in_force_.data(), count),
                             std::span<int>(raw_shown_.data(), count));
  for (std::size_t k = 0; k < count; ++k) {
    const int id = shown[k].id;
    if (id >= 0 && static_cast<std::size_t>(id) < raw_.size()) raw_[static_cast<std::size_t>(id)] = raw_shown_[k];
  }
  overall_ = 0;
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    if (raw_[i] != kNotShown) overall_ = std::max(overall_, filters_[i].update(params_, input.t_s, raw_[i]));
  }
  for (int level = 1; level <= overall_; ++level) {
    double& first = first_[static_cast<std::size_t>(level - 1)];
    if (first < 0.0) first = input.t_s;
  }
}

}  // namespace deconflict::sim
