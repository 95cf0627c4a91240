#include <deconflict/strategies/es.hpp>

#include "baseline_common.hpp"

namespace deconflict::strategies {

EsStrategy::EsStrategy(const StrategyContext& context)
    : guidance_(context.guidance, context.plan, context.max_intruders) {
  // ES's parameters are the scenario's avoidance block; strategy_params.es takes the right-of-way rule alone.
  detail::ParamReader r(context, "es");
  r.readRightOfWay("right_of_way", right_of_way_);
  r.finish();
  guidance_.setRightOfWay(right_of_way_, context.aircraft_number);
}

ParameterList EsStrategy::parameters() const {
  // Listed only when set, so that the summaries of the paper's ES keep their bytes.
  if (right_of_way_ == core::RightOfWay::kNone) return {};
  return {{"right_of_way", std::string(core::toString(right_of_way_))}};
}

core::StrategyOutput EsStrategy::decide(const core::StrategyInput& input) {
  last_ = guidance_.update(input.t_s, input.own, input.intruders, input.airVelocity());
  core::StrategyOutput out;
  out.heading_rad = last_.heading_rad;
  out.elevation_rad = last_.elevation_rad;
  out.speed_mps = input.airVelocity().norm();  // ES never changes its (air)speed
  out.phase = last_.phase;
  out.es = {last_.holding, last_.stage};
  out.mode = last_.mode;
  out.status = last_.status;
  out.conflict = last_.conflict;
  out.plan_time_s = last_.plan_time_s;
  return out;
}

}  // namespace deconflict::strategies
