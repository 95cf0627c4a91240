#pragma once
// Bring your own strategy: a Python object with decide(input) -> (heading_rad, elevation_rad, speed_mps[, phase])
// flown by the library's engine as a strategies::Strategy, beside the built-in ones, with the same model, limits,
// metrics, summaries and sweep records (docs/python.md).
#include <deconflict/core/plan.hpp>
#include <deconflict/core/guidance.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/scenario.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

namespace deconflict::python {

namespace py = pybind11;

/// What a Python strategy is built from, one per flight (deconflict.FlightContext): the plan and the settings of
/// the scenario it flies. The intruders' true motion is not in it.
struct FlightContext {
  core::PlannedPath plan;
  core::GuidanceParams guidance;
  model::FixedWingLimits limits;
  std::vector<std::string> intruder_ids;
  double duration_s = 0.0;
};
FlightContext flightContext(const sim::Scenario& scenario);

/// A Python strategy as `run` and `sweep` are given it: a class, built per flight as cls(context), or an instance,
/// used for every flight (its reset(context) called first, if it has one).
struct PythonStrategySpec {
  py::object object;
  std::string name;      ///< its `name` attribute, else its class's name
  bool is_class = false;
};
/// Reads a spec from what the caller passed. Raises TypeError unless it has a decide method.
PythonStrategySpec pythonStrategySpec(py::handle object);

/// The strategy for one flight of `scenario`. Takes the GIL itself (it may run on a sweep's worker threads).
std::unique_ptr<strategies::Strategy> makePythonStrategy(const PythonStrategySpec& spec, const sim::Scenario& scenario);

/// The Python classes a strategy sees (FlightContext, PlanSample, StrategyInput, Intruder).
void bindStrategyTypes(py::module_& m);

}  // namespace deconflict::python
