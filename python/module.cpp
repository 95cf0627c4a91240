// deconflict._deconflict: the library for Python (docs/python.md). The package deconflict/ (pure Python) puts the
// friendly signatures and numpy's structured arrays around it. Every result is the library's own: decide's answer,
// summary.json, the trace's columns, the sweep's lines, converted to Python objects under the same names; the GIL is
// released while C++ runs.
#include "columns.hpp"
#include "convert.hpp"
#include "python_strategy.hpp"

#include <deconflict/eval/flight.hpp>
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/io/bands_csv.hpp>
#include <deconflict/io/daa.hpp>
#include <deconflict/io/decide.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/summary.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/trace_csv.hpp>
#include <deconflict/io/traffic.hpp>
#include <deconflict/report/report.hpp>
#include <deconflict/report/swarm_page.hpp>
#include <deconflict/strategies/registry.hpp>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace deconflict::python {
namespace {

using ojson = nlohmann::ordered_json;
using namespace pybind11::literals;

std::string fspath(py::handle path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

/// What `run` flies: a path (scenario YAML or .daa) or a dict with a scenario YAML's keys ("<dict>" in errors).
io::LoadedScenario loadScenario(py::handle scenario, const io::DaaRunOptions& daa) {
  if (py::isinstance<py::dict>(scenario)) {
    if (!daa.settings.empty() || daa.r_safe_m || daa.c_r)
      throw py::value_error("r_safe_m, c_r and settings are for .daa files; a scenario dict has avoidance.r_safe_m, ...");
    const std::string text = yamlText(scenario, "scenario");
    py::gil_scoped_release nogil;
    return io::loadScenarioText(text, "<dict>");
  }
  const std::string path = fspath(scenario);
  py::gil_scoped_release nogil;
  return io::loadRunFile(path, daa);
}

/// A Python strategy flies under its own name: one a built-in strategy (or another of the sweep's) has is refused, as
/// run() and sweep() both say.
void refuseTakenName(const std::string& name, const std::vector<std::string>& others) {
  const std::vector<std::string_view> known = strategies::strategyNames();
  if (std::find(known.begin(), known.end(), name) != known.end() ||
      std::find(others.begin(), others.end(), name) != others.end())
    throw py::value_error("strategy name '" + name + "' is taken; give the class a `name` of its own");
}

// The directory guard of the CLI (io::guardOutputDirectory), its refusal naming Python's keyword.
constexpr const char* kForce = "force=True";
// How errors name the wrapper's strategy_params= (each entry spelt STRATEGY.KEY=VALUE, as --strategy-param takes it).
constexpr const char* kStrategyParams = "strategy_params";

py::tuple run(py::handle scenario, py::handle strategy, py::handle out, bool with_report, const std::string& integration,
              std::optional<double> r_safe_m, std::optional<double> c_r, py::handle settings, bool force,
              bool with_bands, const std::vector<std::string>& strategy_params) {
  if (integration != "fixed" && integration != "sweep")
    throw py::value_error("integration: expected \"fixed\" or \"sweep\", got \"" + integration + "\"");
  if (with_report && out.is_none()) throw py::value_error("report=True needs out=DIR (the report is DIR/report.html)");
  if (with_bands && out.is_none()) throw py::value_error("bands=True needs out=DIR (the bands are DIR/bands.csv)");
  io::DaaRunOptions daa;
  if (!settings.is_none()) daa.settings = std::filesystem::path(fspath(settings));
  daa.r_safe_m = r_safe_m;
  daa.c_r = c_r;
  io::LoadedScenario loaded = loadScenario(scenario, daa);
  // strategy_params={...} over the file's, as `run --strategy-param` (the wrapper spells each entry as its text).
  eval::overlayStrategyParams(loaded.scenario.strategy_params,
                              io::readStrategyParamOptions(strategy_params, kStrategyParams, loaded.scenario));
  const sim::Scenario& s = loaded.scenario;
  std::unique_ptr<strategies::Strategy> flown;
  if (strategy.is_none() || py::isinstance<py::str>(strategy)) {
    flown = strategies::makeStrategy(strategy.is_none() ? loaded.strategy : strategy.cast<std::string>(), s);
  } else {
    const PythonStrategySpec spec = pythonStrategySpec(strategy);
    refuseTakenName(spec.name, {});
    flown = makePythonStrategy(spec, s);
  }
  const sim::IntegrationPolicy policy = integration == "sweep" ? eval::sweepPolicy(s) : s.fixedStepPolicy();
  const std::string dir = out.is_none() ? std::string() : fspath(out);
  if (!dir.empty()) io::guardOutputDirectory(dir, io::runIdentity(s.name, std::string(flown->name())), force, kForce);
  TraceColumns trace;
  ojson summary;
  {
    py::gil_scoped_release nogil;
    if (dir.empty()) {
      summary = io::summaryJson(loaded, eval::flyScenario(s, *flown, &trace, policy));
    } else {
      summary = io::runScenario(loaded, *flown, dir, policy, &trace, with_bands).summary;
      if (with_report) {
        report::ReportOptions options;
        options.title = "deconflict: " + s.name + " (" + std::string(flown->name()) + ")";
        report::writeReport({dir}, std::filesystem::path(dir) / "report.html", options);
      }
    }
  }
  return py::make_tuple(toPython(summary), trace.arrays(io::uavIds(s)));
}

// The trace rows of a traffic flight kept for numpy (trace.csv's columns). Needs no GIL while the flight writes.
class TrafficColumns final : public eval::TrafficTraceSink {
 public:
  void write(const eval::TrafficTraceRow& r) override { rows_.push_back(r); }
  py::dict arrays(const sim::Scenario& s) const {
    const auto n = static_cast<py::ssize_t>(rows_.size());
    py::array_t<double> t(n), x(n), y(n), z(n), vx(n), vy(n), vz(n);
    py::array_t<std::int64_t> aircraft(n), neighbours(n);
    py::array_t<bool> equipped(n);
    py::list ids, phases;
    for (py::ssize_t k = 0; k < n; ++k) {
      const eval::TrafficTraceRow& r = rows_[static_cast<std::size_t>(k)];
      t.mutable_at(k) = r.t_s;
      aircraft.mutable_at(k) = r.aircraft;
      equipped.mutable_at(k) = r.equipped;
      x.mutable_at(k) = r.position_m.x();
      y.mutable_at(k) = r.position_m.y();
      z.mutable_at(k) = r.position_m.z();
      vx.mutable_at(k) = r.velocity_mps.x();
      vy.mutable_at(k) = r.velocity_mps.y();
      vz.mutable_at(k) = r.velocity_mps.z();
      neighbours.mutable_at(k) = r.neighbours;
      ids.append(s.aircraft[static_cast<std::size_t>(r.aircraft)].id);
      phases.append(r.equipped ? std::string(core::toString(r.phase)) : std::string());
    }
    py::module_ np = py::module_::import("numpy");
    py::dict d;
    d["t_s"] = t;
    d["aircraft"] = aircraft;
    d["id"] = np.attr("array")(ids, "dtype"_a = "str");
    d["equipped"] = equipped;
    d["x_m"] = x;
    d["y_m"] = y;
    d["z_m"] = z;
    d["vx_mps"] = vx;
    d["vy_mps"] = vy;
    d["vz_mps"] = vz;
    d["phase"] = np.attr("array")(phases, "dtype"_a = "str");
    d["neighbours"] = neighbours;
    return d;
  }

 private:
  std::vector<eval::TrafficTraceRow> rows_;
};

// pairs.csv's columns (every losing pair) and arrivals.csv's (every aircraft), as numpy arrays; NaN where arrivals.csv
// leaves a cell empty.
py::dict lossColumns(const eval::TrafficSummary& s) {
  const auto n = static_cast<py::ssize_t>(s.losses.size());
  py::array_t<double> d_min(n), t_d_min(n), first(n);
  py::array_t<bool> nmac(n);
  py::list a, b, kind;
  for (py::ssize_t k = 0; k < n; ++k) {
    const eval::TrafficLoss& l = s.losses[static_cast<std::size_t>(k)];
    a.append(l.a);
    b.append(l.b);
    kind.append(sim::toString(l.kind));
    d_min.mutable_at(k) = l.d_min_m;
    t_d_min.mutable_at(k) = l.t_d_min_s;
    first.mutable_at(k) = l.first_s;
    nmac.mutable_at(k) = l.nmac;
  }
  py::module_ np = py::module_::import("numpy");
  py::dict d;
  d["a"] = np.attr("array")(a, "dtype"_a = "str");
  d["b"] = np.attr("array")(b, "dtype"_a = "str");
  d["kind"] = np.attr("array")(kind, "dtype"_a = "str");
  d["d_min_m"] = d_min;
  d["t_d_min_s"] = t_d_min;
  d["first_s"] = first;
  d["nmac"] = nmac;
  return d;
}

py::dict arrivalColumns(const eval::TrafficSummary& s) {
  const auto n = static_cast<py::ssize_t>(s.outcomes.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  py::array_t<bool> equipped(n), has_destination(n), arrived(n);
  py::array_t<double> arrival(n), route(n), ratio(n), flight(n), flown(n), extra_d(n), extra_t(n);
  py::list ids;
  for (py::ssize_t k = 0; k < n; ++k) {
    const eval::AircraftOutcome& o = s.outcomes[static_cast<std::size_t>(k)];
    ids.append(o.id);
    equipped.mutable_at(k) = o.equipped;
    has_destination.mutable_at(k) = o.has_destination;
    arrived.mutable_at(k) = o.arrived;
    arrival.mutable_at(k) = o.arrived ? o.arrival_s : nan;
    route.mutable_at(k) = o.has_destination ? o.route_s : nan;
    ratio.mutable_at(k) = o.arrived && o.route_s > 0.0 ? o.arrival_s / o.route_s : nan;
    flight.mutable_at(k) = o.equipped ? o.flight_s : nan;
    flown.mutable_at(k) = o.flown_m;
    extra_d.mutable_at(k) = o.arrived ? o.extra_distance_m : nan;
    extra_t.mutable_at(k) = o.arrived ? o.extra_time_s : nan;
  }
  py::module_ np = py::module_::import("numpy");
  py::dict d;
  d["id"] = np.attr("array")(ids, "dtype"_a = "str");
  d["equipped"] = equipped;
  d["has_destination"] = has_destination;
  d["arrived"] = arrived;
  d["arrival_s"] = arrival;
  d["route_s"] = route;
  d["arrival_ratio"] = ratio;
  d["flight_s"] = flight;
  d["flown_m"] = flown;
  d["extra_distance_m"] = extra_d;
  d["extra_time_s"] = extra_t;
  return d;
}

py::tuple swarm(const std::string& workload, std::size_t agents, const std::string& strategy, std::uint64_t seed,
                py::handle out, int threads, bool force, std::size_t trace_max_aircraft, const py::dict& params,
                const std::vector<std::string>& strategy_params) {
  eval::WorkloadParams p;
  p.agents = agents;
  p.seed = seed;
  // The workload's parameters by their names in eval::WorkloadParams (and the CLI's --options).
  const std::map<std::string, double*> numbers = {
      {"speed_mps", &p.speed_mps},         {"altitude_m", &p.altitude_m},   {"r_safe_m", &p.r_safe_m},
      {"radius_m", &p.radius_m},           {"density_per_km3", &p.density_per_km3}, {"band_m", &p.band_m},
      {"length_m", &p.length_m},           {"width_m", &p.width_m},         {"duration_s", &p.duration_s},
      {"conflict_range_m", &p.conflict_range_m}};
  for (auto [key, value] : params) {
    const std::string k = py::str(key);
    if (auto it = numbers.find(k); it != numbers.end()) {
      *it->second = value.cast<double>();
    } else if (k == "flows") {
      p.flows = value.cast<int>();
    } else if (k == "max_neighbours") {
      p.max_neighbours = value.cast<std::size_t>();
    } else {
      std::string known = "flows, max_neighbours";
      for (const auto& [name, _] : numbers) known += ", " + name;
      throw py::value_error("swarm: unknown parameter '" + k + "' (known: " + known + ")");
    }
  }
  const std::string dir = out.is_none() ? std::string() : fspath(out);
  TrafficColumns trace;
  io::TrafficRunOptions options;
  options.tool = "deconflict swarm";
  options.flight.threads = threads;
  options.flight.sink = &trace;
  options.flight.trace_max_aircraft = trace_max_aircraft;
  options.force = force;
  options.force_option = kForce;
  options.strategy_params = strategy_params;
  options.strategy_params_option = kStrategyParams;
  std::optional<io::SwarmRun> r;
  {
    py::gil_scoped_release nogil;
    r.emplace(io::runSwarm(workload, p, strategy, dir, options));
  }
  return py::make_tuple(toPython(r->summary_json), trace.arrays(r->loaded.scenario), lossColumns(r->summary),
                        arrivalColumns(r->summary));
}

py::tuple sweep(py::handle model, std::uint64_t encounters, std::uint64_t seed, py::handle strategies, int threads,
                py::handle out, bool progress, bool force, const std::string& equipage, const std::string& right_of_way,
                const std::vector<std::string>& strategy_params) {
  eval::SweepSpec spec;
  spec.model_file = fspath(model);
  spec.encounters = encounters;
  spec.seed = seed;
  io::parseEquipage(equipage, spec, "equipage");  // as the CLI's --equipage: own, all or own,all
  spec.right_of_way = right_of_way;
  // "es, none" as the CLI's --strategy reads it; a list of names and Python strategies item by item.
  const py::object items =
      py::isinstance<py::str>(strategies) ? py::cast(io::nameList(strategies.cast<std::string>(), "strategies"))
                                          : py::reinterpret_borrow<py::object>(strategies);
  for (py::handle item : items) {
    if (py::isinstance<py::str>(item)) {
      spec.strategies.push_back(item.cast<std::string>());
      continue;
    }
    auto python = std::make_shared<PythonStrategySpec>(pythonStrategySpec(item));
    refuseTakenName(python->name, spec.strategies);
    // One object flown on several threads at once would mix the flights' states.
    if (threads > 1 && !python->is_class)
      throw py::value_error("with threads > 1 a Python strategy must be a class (one instance per encounter), got "
                            "an instance of " + python->name);
    spec.strategies.push_back(python->name);
    // The spec (and its Python object) is shared, not copied: copies would touch Python's counts without the GIL.
    spec.makers[python->name] = [python](const sim::Scenario& s) { return makePythonStrategy(*python, s); };
  }
  io::checkNameList(spec.strategies, "strategies");
  spec.strategies = eval::withReference(std::move(spec.strategies));  // `none` beside them, as `deconflict sweep`
  const std::string dir = out.is_none() ? std::string() : fspath(out);
  // The records are the sweep's lines (encounters.jsonl) field for field, taken as JSON objects before they are
  // printed (io::encounterJson, the lines' one source), not parsed back. An encounter's objects wait here until its
  // block of encounters is done (on a worker thread, in any order), then join the tables in index order.
  JsonTables records;
  std::mutex pending_mutex;
  std::map<std::uint64_t, std::vector<ojson>> pending;
  const eval::EncounterText lines = [&](const encounters::Encounter& e, std::span<const eval::SweepRecord> done,
                                        std::string& text) {
    std::vector<ojson> objects;
    objects.reserve(done.size());
    for (const eval::SweepRecord& r : done) {
      objects.push_back(io::sweepLineJson(spec, e, r));
      if (!dir.empty()) text.append(objects.back().dump()).append(1, '\n');  // as io::encounterJsonLines
    }
    const std::lock_guard<std::mutex> lock(pending_mutex);
    pending.emplace(e.index, std::move(objects));
  };
  const auto started = std::chrono::steady_clock::now();
  // After each block of encounters (on this thread): its records into the tables, then Ctrl-C stops the sweep
  // (Python sees signals only when it holds the GIL).
  const eval::SweepProgress report_progress = [&](std::uint64_t done, std::uint64_t total) {
    for (const auto& [index, objects] : pending)
      for (const ojson& object : objects) records.addRow(object);
    pending.clear();
    if (progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::fprintf(stderr, "\r  %llu/%llu encounters, %.0f/s   %s", static_cast<unsigned long long>(done),
                   static_cast<unsigned long long>(total), static_cast<double>(done) / s, done == total ? "\n" : "");
    }
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  ojson summary;
  {
    py::gil_scoped_release nogil;
    spec.model = io::loadEncounterModel(spec.model_file);
    spec.strategy_params = io::sweepStrategyParams(spec, strategy_params, kStrategyParams, "right_of_way");
    // With out=DIR the directory is written block by block as the CLI's sweep writes it (io::SweepDirectory), so
    // that Ctrl-C leaves the encounters done, a summary marked incomplete and the checkpoint `--resume` reads.
    std::optional<io::SweepDirectory> files;
    eval::SweepControl control;
    if (!dir.empty()) {
      eval::checkSweepSpec(spec);  // a bad strategy fails before the directory is touched
      io::guardOutputDirectory(dir, io::sweepIdentity(io::sweepSettingsJson(spec)), force, kForce);
      files = io::SweepDirectory::create(spec, dir);
      control.commit = [&](std::uint64_t, std::uint64_t to, std::span<const eval::SweepRecord> done,
                           const std::string& text) { files->append(to, done, text); };
    }
    try {
      const eval::SweepSlice slice = eval::runSweep(spec, 0, spec.encounters, threads, lines, report_progress, control);
      summary = files ? files->writeSummary() : io::sweepSummaryJson(spec, slice.records);
    } catch (py::error_already_set& e) {
      bool interrupted = false;
      {
        py::gil_scoped_acquire gil;
        interrupted = e.matches(PyExc_KeyboardInterrupt);
      }
      if (!files || !interrupted) throw;
      const ojson partial = files->writeSummary();
      bool resumable = true;
      for (const std::string& name : spec.strategies) resumable = resumable && spec.makers.count(name) == 0;
      const std::string what =
          "sweep interrupted after " + partial["encounters_done"].dump() + " of " + partial["encounters"].dump() +
          " encounters; " + dir + " holds them, its summary marked incomplete" +
          (resumable ? "; `deconflict sweep --resume " + dir + "` finishes it"
                     : " (a sweep of Python strategies is not resumed: fly it again)");
      py::gil_scoped_acquire gil;
      PyErr_SetString(PyExc_KeyboardInterrupt, what.c_str());
      throw py::error_already_set();
    }
  }
  return py::make_tuple(records.arrays(), toPython(summary));
}

/// The answer of one line of a decision service as Python objects; its error as ValueError "field: what" (the
/// service's "line N: " says nothing about one call).
py::object answer(const std::string& text, int line_number) {
  const ojson result = ojson::parse(text);
  if (result.contains("error")) {
    std::string what = result["error"].get<std::string>();
    const std::string prefix = "line " + std::to_string(line_number) + ": ";
    if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
    throw py::value_error(what);
  }
  return toPython(result);
}

// One stateless decision line's answer text (`bands`: with decide --bands's bands).
std::string decideText(py::handle ownship, py::handle intruders, py::handle params, bool bands) {
  ojson line;
  line["ownship"] = toJson(ownship, "ownship");
  line["intruders"] = toJson(intruders, "intruders");
  if (!params.is_none()) line["params"] = toJson(params, "params");
  const std::string text = line.dump();
  py::gil_scoped_release nogil;
  return io::decideLine(text, 1, bands);
}

py::object decide(py::handle ownship, py::handle intruders, py::handle params, bool bands) {
  return answer(decideText(ownship, intruders, params, bands), 1);
}

/// deconflict.bands: decide --bands's bands as numpy arrays: manoeuvre ("instantaneous", "kinematic") -> dimension
/// -> {"lower_<unit>", "upper_<unit>": float64, "region": str}, the units of the contract (rad, mps, m).
py::dict bands(py::handle ownship, py::handle intruders, py::handle params) {
  const std::string text = decideText(ownship, intruders, params, true);
  (void)answer(text, 1);  // an error line raises, as decide does
  const ojson result = ojson::parse(text);
  py::module_ np = py::module_::import("numpy");
  py::dict out;
  for (const auto& [manoeuvre, key] : {std::pair{"instantaneous", "bands"}, std::pair{"kinematic", "kinematic_bands"}}) {
    py::dict dims;
    for (const auto& [dim, list] : result[key].items()) {
      const auto n = static_cast<py::ssize_t>(list.size());
      std::string lo_key, hi_key;
      for (const auto& [k, v] : list.front().items()) {
        if (k.rfind("lower_", 0) == 0) lo_key = k;
        if (k.rfind("upper_", 0) == 0) hi_key = k;
      }
      py::array_t<double> lo(n), hi(n);
      py::list regions;
      for (py::ssize_t j = 0; j < n; ++j) {
        const ojson& b = list[static_cast<std::size_t>(j)];
        lo.mutable_at(j) = b[lo_key].get<double>();
        hi.mutable_at(j) = b[hi_key].get<double>();
        regions.append(b["region"].get<std::string>());
      }
      py::dict d;
      d[py::str(lo_key)] = lo;
      d[py::str(hi_key)] = hi;
      d["region"] = np.attr("array")(regions, "dtype"_a = "str");
      dims[py::str(dim)] = d;
    }
    out[manoeuvre] = dims;
  }
  return out;
}

/// deconflict.read_bands: a run's bands.csv (run(..., bands=True)) as numpy columns under the file's names.
py::dict readBands(py::handle run_dir) {
  const std::vector<io::BandsCsvRow> rows = io::readBandsCsv(std::filesystem::path(fspath(run_dir)) / "bands.csv");
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::array_t<double> t(n), lo(n), hi(n);
  py::list man, dim, unit, region;
  for (py::ssize_t k = 0; k < n; ++k) {
    const io::BandsCsvRow& r = rows[static_cast<std::size_t>(k)];
    t.mutable_at(k) = r.t_s;
    lo.mutable_at(k) = r.lower;
    hi.mutable_at(k) = r.upper;
    man.append(r.manoeuvre);
    dim.append(r.dimension);
    unit.append(r.unit);
    region.append(r.region);
  }
  py::module_ np = py::module_::import("numpy");
  py::dict d;
  d["t_s"] = t;
  d["manoeuvre"] = np.attr("array")(man, "dtype"_a = "str");
  d["dimension"] = np.attr("array")(dim, "dtype"_a = "str");
  d["lower"] = lo;
  d["upper"] = hi;
  d["unit"] = np.attr("array")(unit, "dtype"_a = "str");
  d["region"] = np.attr("array")(region, "dtype"_a = "str");
  return d;
}

/// deconflict.RobustDecider: the stateful es-robust service of `deconflict decide --strategy es-robust`, one call a
/// line, for one caller at a time (a session is one ownship's memory).
class RobustDecider {
 public:
  RobustDecider(py::handle params, py::handle plan)
      : params_(params.is_none() ? ojson() : toJson(params, "params")),
        plan_(plan.is_none() ? ojson() : toJson(plan, "plan")) {}
  py::object decide(py::handle t_s, py::handle ownship, py::handle intruders) {
    ojson line;
    line["t_s"] = toJson(t_s, "t_s");  // checked by the service, which names the field: "t_s: expected a number"
    line["ownship"] = toJson(ownship, "ownship");
    line["intruders"] = toJson(intruders, "intruders");
    if (!params_.is_null()) line["params"] = params_;
    if (!plan_.is_null()) line["plan"] = plan_;
    const std::string text = line.dump();
    std::string out;
    int number = 0;
    {
      py::gil_scoped_release nogil;
      const std::lock_guard<std::mutex> lock(*mutex_);
      number = ++lines_;
      out = session_.line(text, number);
    }
    return answer(out, number);
  }

 private:
  ojson params_, plan_;  // sent with every line: a session takes them from its first and checks the others
  io::RobustDecideSession session_;
  int lines_ = 0;
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
};

}  // namespace
}  // namespace deconflict::python

PYBIND11_MODULE(_deconflict, m) {
  namespace py = pybind11;
  using namespace deconflict;
  using namespace deconflict::python;
  using namespace pybind11::literals;
  m.doc() = "deconflict's C++ library (use the package deconflict; docs/python.md)";
  m.attr("__version__") = DECONFLICT_VERSION;
  // Bad files name file:line: key, as the CLI prints them; broken preconditions name the function and the value.
  py::register_exception<io::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<PreconditionError>(m, "PreconditionError", PyExc_ValueError);
  bindStrategyTypes(m);

  m.def("run", &run, "scenario"_a, "strategy"_a = py::none(), "out"_a = py::none(), "report"_a = false,
        "integration"_a = "fixed", "r_safe_m"_a = py::none(), "c_r"_a = py::none(), "settings"_a = py::none(),
        "force"_a = false, "bands"_a = false, "strategy_params"_a = std::vector<std::string>());
  m.def("sweep", &sweep, "model"_a, "encounters"_a, "seed"_a, "strategies"_a, "threads"_a, "out"_a = py::none(),
        "progress"_a = false, "force"_a = false, "equipage"_a = "own", "right_of_way"_a = "",
        "strategy_params"_a = std::vector<std::string>());
  m.def("decide", &decide, "ownship"_a, "intruders"_a, "params"_a = py::none(), "bands"_a = false);
  m.def("bands", &bands, "ownship"_a, "intruders"_a, "params"_a = py::none());
  m.def("read_bands", &readBands, "run_dir"_a);
  m.def("swarm", &swarm, "workload"_a, "agents"_a, "strategy"_a, "seed"_a, "out"_a, "threads"_a, "force"_a,
        "trace_max_aircraft"_a, "params"_a, "strategy_params"_a = std::vector<std::string>());
  m.def("strategy_names", [] {
    std::vector<std::string> names;
    for (std::string_view n : strategies::strategyNames()) names.emplace_back(n);
    return names;
  });
  m.def(
      "export_daa",
      [](py::handle run_dir, py::handle out) {
        const std::string dir = fspath(run_dir);
        const std::string file = out.is_none() ? std::string() : fspath(out);
        py::gil_scoped_release nogil;
        io::requireOutputsOf(dir, "deconflict run", "export_daa", io::kExportDaaWants);
        return io::writeDaa(dir, file).string();
      },
      "run_dir"_a, "out"_a = py::none());
  m.def(
      "report",
      [](const std::vector<std::string>& run_dirs, py::handle out, const std::string& title) {
        std::vector<std::filesystem::path> dirs(run_dirs.begin(), run_dirs.end());
        report::ReportOptions options;
        if (!title.empty()) options.title = title;
        const std::string file = fspath(out);
        py::gil_scoped_release nogil;
        // Swarm runs (or one directory of them) get the swarm page, as `deconflict report` gives them.
        if (const auto swarms = report::swarmRunDirs(dirs); !swarms.empty()) report::writeSwarmReport(swarms, file, title);
        else report::writeReport(dirs, file, options);
        return file;
      },
      "run_dirs"_a, "out"_a, "title"_a = "");

  py::class_<RobustDecider>(m, "RobustDecider")
      .def(py::init<py::handle, py::handle>(), "params"_a = py::none(), "plan"_a = py::none())
      .def("decide", &RobustDecider::decide, "t_s"_a, "ownship"_a, "intruders"_a);
}
