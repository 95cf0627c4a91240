// Bands over a flight (include/deconflict/sim/bands_observer.hpp).
#include <deconflict/sim/bands_observer.hpp>

#include <deconflict/core/strategy_io.hpp>

#include <algorithm>
#include <cmath>

namespace deconflict::sim {

core::BandsParams bandsParamsFor(const core::AlertingParams& alerting, const model::FixedWingLimits& limits,
                                 double speed_mps) {
  requireFinite("bandsParamsFor", "speed_mps", speed_mps);
  if (!(speed_mps > 0.0)) detail::throwPrecondition("bandsParamsFor", "speed_mps = " + detail::str(speed_mps) + " must be > 0");
  limits.validate();
  core::BandsParams p = core::BandsParams::fromAlerting(alerting);
  p.speed_min_mps = limits.speed_min_mps;
  p.speed_max_mps = limits.speed_max_mps;
  p.vertical_speed_max_mps = limits.speed_max_mps * std::sin(limits.climb_max_rad);
  p.vertical_rate_mps = limits.speed_min_mps * std::sin(limits.climb_max_rad);
  p.turn_rate_rad_s = limits.turnRateMaxAt(speed_mps);
  p.horizontal_accel_mps2 = limits.acceleration_max_mps2;
  p.vertical_accel_mps2 = speed_mps * limits.elevation_rate_max_rad_s;
  return p;
}

BandsObserver::BandsObserver(const core::BandsParams& params, std::size_t intruders, BandsSink& sink)
    : solver_(params, intruders), sink_(sink) {}

void BandsObserver::onDecision(const DecisionView& d) {
  const core::StrategyInput& input = *d.input;
  for (const core::Manoeuvre man : {core::Manoeuvre::kInstantaneous, core::Manoeuvre::kKinematic}) {
    for (const core::BandDimension dim : core::kBandDimensions)
      sink_.write(input.t_s, dim, man, solver_.compute(dim, man, input.own, input.intruders));
  }
}

}  // namespace deconflict::sim
