#include "python_strategy.hpp"

#include <deconflict/strategies/registry.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

namespace deconflict::python {

namespace {

/// An intruder as a Python strategy sees it: the scenario's id, its place in the list, position and velocity.
struct IntruderView {
  std::string id;
  int index = 0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};

/// core::StrategyInput for Python (deconflict.StrategyInput).
struct InputView {
  double t_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double speed_mps = 0.0;  ///< |velocity_mps| as the library computes it, so that a strategy can keep it bit for bit
  double bank_rad = 0.0;
  std::vector<IntruderView> intruders;
};

std::string typeName(py::handle o) { return py::str(py::type::of(o).attr("__name__")); }

/// The reported phases a Python strategy may name, and what they are in the generic telemetry.
struct PhaseName {
  std::string_view name;
  core::Phase phase;
  bool holding;
};
constexpr std::array<PhaseName, 4> kPhases = {{{"nominal", core::Phase::kNominal, false},
                                               {"avoiding", core::Phase::kAvoiding, false},
                                               {"holding", core::Phase::kAvoiding, true},
                                               {"recovering", core::Phase::kRecovering, false}}};

class PythonStrategy final : public strategies::Strategy {
 public:
  PythonStrategy(std::string name, py::object object, FlightContext context)
      : name_(std::move(name)), object_(std::move(object)), decide_(object_.attr("decide")),
        context_(std::move(context)) {}
  // The Python references are dropped with the GIL held: a sweep destroys its strategies on worker threads.
  ~PythonStrategy() override {
    py::gil_scoped_acquire gil;
    decide_ = py::object();
    object_ = py::object();
  }
  PythonStrategy(const PythonStrategy&) = delete;
  PythonStrategy& operator=(const PythonStrategy&) = delete;

  std::string_view name() const noexcept override { return name_; }
  strategies::Provenance provenance() const noexcept override { return strategies::Provenance::kUser; }
  strategies::ParameterList parameters() const override { return {}; }
  core::PlanSample plannedAt(double t_s) const noexcept override { return context_.plan.at(t_s); }

  // Unlike the built-in strategies this allocates (a Python call always does) and holds the GIL while Python runs:
  // on a sweep's threads the built-in strategies fly in parallel, the Python ones one decision at a time.
  core::StrategyOutput decide(const core::StrategyInput& input) override {
    InputView view;
    view.t_s = input.t_s;
    view.position_m = input.own.position_m;
    view.velocity_mps = input.own.velocity_mps;
    view.speed_mps = input.own.velocity_mps.norm();
    view.bank_rad = input.bank_rad;
    view.intruders.reserve(input.intruders.size());
    for (std::size_t i = 0; i < input.intruders.size(); ++i) {
      const core::IntruderState& b = input.intruders[i];
      const int id = b.id >= 0 ? b.id : static_cast<int>(i);
      view.intruders.push_back({static_cast<std::size_t>(id) < context_.intruder_ids.size()
                                    ? context_.intruder_ids[static_cast<std::size_t>(id)]
                                    : std::to_string(id),
                                id, b.position_m, b.velocity_mps});
    }
    py::gil_scoped_acquire gil;
    const py::object result = decide_(std::move(view));
    return output(result, input.t_s);
  }

 private:
  [[noreturn]] void fail(double t_s, const std::string& what) const {
    throw py::value_error(name_ + ".decide at t = " + std::to_string(t_s) + " s: " + what);
  }

  core::StrategyOutput output(const py::object& result, double t_s) const {
    const char* shape = "expected (heading_rad, elevation_rad, speed_mps) or (heading_rad, elevation_rad, speed_mps, phase)";
    if (!py::isinstance<py::tuple>(result) && !py::isinstance<py::list>(result)) fail(t_s, std::string(shape) + ", got " + typeName(result));
    const py::sequence items = result.cast<py::sequence>();
    if (items.size() != 3 && items.size() != 4) fail(t_s, std::string(shape) + ", got " + std::to_string(items.size()) + " values");
    core::StrategyOutput out;
    double* fields[] = {&out.heading_rad, &out.elevation_rad, &out.speed_mps};
    const char* names[] = {"heading_rad", "elevation_rad", "speed_mps"};
    for (std::size_t k = 0; k < 3; ++k) {
      try {
        *fields[k] = items[k].cast<double>();
      } catch (const py::cast_error&) {
        fail(t_s, std::string(names[k]) + ": expected a number, got " + typeName(items[k]));
      }
      if (!std::isfinite(*fields[k])) fail(t_s, std::string(names[k]) + ": must be finite, got " + std::to_string(*fields[k]));
    }
    if (!(out.speed_mps > 0.0)) fail(t_s, "speed_mps: must be > 0, got " + std::to_string(out.speed_mps));
    if (items.size() == 4) {
      const py::object phase = items[3];
      const std::string word = py::isinstance<py::str>(phase) ? phase.cast<std::string>() : std::string();
      const auto p = std::find_if(kPhases.begin(), kPhases.end(), [&](const PhaseName& n) { return n.name == word; });
      if (p == kPhases.end()) fail(t_s, "phase: expected one of nominal | avoiding | holding | recovering, got " + std::string(py::repr(phase)));
      out.phase = p->phase;
      out.es.holding = p->holding;
    }
    // Episodes, the first alert and the time off the plan are measured from the phase (docs/design.md section 6.3);
    // `conflict` stays false, as a Python strategy does not say what it detected.
    out.plan_time_s = t_s;
    return out;
  }

  std::string name_;
  py::object object_;
  py::object decide_;
  FlightContext context_;
};

}  // namespace

FlightContext flightContext(const sim::Scenario& scenario) {
  const strategies::StrategyContext c = strategies::contextFor(scenario);
  FlightContext out{c.plan, c.guidance, c.limits, {}, scenario.duration_s};
  for (const auto& b : scenario.intruders) out.intruder_ids.push_back(b.id);
  return out;
}

PythonStrategySpec pythonStrategySpec(py::handle object) {
  if (!py::hasattr(object, "decide")) {
    throw py::type_error("a strategy is a name or a Python class (or object) with decide(input) -> (heading_rad, "
                         "elevation_rad, speed_mps[, phase]); got " + typeName(object));
  }
  PythonStrategySpec spec;
  spec.object = py::reinterpret_borrow<py::object>(object);
  spec.is_class = py::isinstance<py::type>(object);
  const py::object named = py::getattr(object, "name", py::none());
  spec.name = py::isinstance<py::str>(named) ? named.cast<std::string>()
                                             : std::string(py::str((spec.is_class ? object : py::type::of(object)).attr("__name__")));
  return spec;
}

std::unique_ptr<strategies::Strategy> makePythonStrategy(const PythonStrategySpec& spec, const sim::Scenario& scenario) {
  FlightContext context = flightContext(scenario);
  py::gil_scoped_acquire gil;
  py::object strategy = spec.object;
  if (spec.is_class) {
    strategy = spec.object(context);
    if (!py::hasattr(strategy, "decide")) throw py::type_error(spec.name + "(context) returned an object without decide");
  } else if (py::hasattr(strategy, "reset")) {
    strategy.attr("reset")(context);
  }
  return std::make_unique<PythonStrategy>(spec.name, std::move(strategy), std::move(context));
}

void bindStrategyTypes(py::module_& m) {
  py::class_<core::PlanSample>(m, "PlanSample", "Where the plan puts the ownship at a time.")
      .def_readonly("position_m", &core::PlanSample::position_m)
      .def_readonly("velocity_mps", &core::PlanSample::velocity_mps)
      .def_readonly("heading_rad", &core::PlanSample::heading_rad)
      .def_readonly("elevation_rad", &core::PlanSample::elevation_rad);

  py::class_<model::FixedWingLimits>(m, "FixedWingLimits", "The fixed-wing model's limits (SI).")
      .def_readonly("turn_rate_max_rad_s", &model::FixedWingLimits::turn_rate_max_rad_s)
      .def_readonly("elevation_rate_max_rad_s", &model::FixedWingLimits::elevation_rate_max_rad_s)
      .def_readonly("bank_max_rad", &model::FixedWingLimits::bank_max_rad)
      .def_readonly("climb_max_rad", &model::FixedWingLimits::climb_max_rad)
      .def_readonly("dive_max_rad", &model::FixedWingLimits::dive_max_rad)
      .def_readonly("speed_min_mps", &model::FixedWingLimits::speed_min_mps)
      .def_readonly("speed_max_mps", &model::FixedWingLimits::speed_max_mps)
      .def_readonly("acceleration_max_mps2", &model::FixedWingLimits::acceleration_max_mps2)
      .def_readonly("t_phi_s", &model::FixedWingLimits::t_phi_s)
      .def_readonly("t_theta_s", &model::FixedWingLimits::t_theta_s);

  py::class_<FlightContext>(m, "FlightContext",
                            "What a Python strategy is built from, once per flight: the plan and the scenario's "
                            "settings (never the intruders' true motion).")
      .def("plan_at", [](const FlightContext& c, double t_s) { return c.plan.at(t_s); }, py::arg("t_s"),
           "The planned state at time t_s (the plan a strategy recovers to; `none` flies plan_at(t + t_sam_s)).")
      .def_property_readonly("t_sam_s", [](const FlightContext& c) { return c.guidance.t_sam_s; })
      .def_property_readonly("r_safe_m", [](const FlightContext& c) { return c.guidance.avoidance.r_safe_m; })
      .def_property_readonly("c_r", [](const FlightContext& c) { return c.guidance.avoidance.c_r; })
      .def_property_readonly("alert_threshold_m",
                             [](const FlightContext& c) { return c.guidance.avoidance.alertThreshold(); })
      .def_readonly("limits", &FlightContext::limits)
      .def_readonly("intruder_ids", &FlightContext::intruder_ids)
      .def_readonly("duration_s", &FlightContext::duration_s);

  py::class_<IntruderView>(m, "Intruder", "An intruder's reported state (never its acceleration).")
      .def_readonly("id", &IntruderView::id)
      .def_readonly("index", &IntruderView::index)
      .def_readonly("position_m", &IntruderView::position_m)
      .def_readonly("velocity_mps", &IntruderView::velocity_mps);

  py::class_<InputView>(m, "StrategyInput", "What a strategy sees once per t_sam.")
      .def_readonly("t_s", &InputView::t_s)
      .def_readonly("position_m", &InputView::position_m)
      .def_readonly("velocity_mps", &InputView::velocity_mps)
      .def_readonly("speed_mps", &InputView::speed_mps)
      .def_readonly("bank_rad", &InputView::bank_rad)
      .def_readonly("intruders", &InputView::intruders);
}

}  // namespace deconflict::python
