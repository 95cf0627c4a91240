"""deconflict for Python: the C++ library's decision, flights and Monte Carlo sweep (docs/python.md).

    import deconflict
    summary, trace = deconflict.run("scenarios/paper/case1.yaml", strategy="es")
    records, summary, _ = deconflict.sweep(encounters=1000, strategies=["es", "none"])

Every result is the library's own, under the names of the CLI's files: decide() answers with the JSON fields of
`deconflict decide`, run() with summary.json and the columns of trace.csv, sweep() with the fields of
encounters.jsonl and summary.json. Bring your own strategy: any class with decide(input) -> (heading_rad,
elevation_rad, speed_mps[, phase]) flies in run() and sweep() beside the built-in ones.
"""

import numbers
import os
import pathlib
from collections import namedtuple

import numpy as np

from . import _deconflict
from ._deconflict import (  # noqa: F401  (the public names)
    FixedWingLimits,
    FlightContext,
    Intruder,
    PlanSample,
    PreconditionError,
    RobustDecider,
    ScenarioError,
    StrategyInput,
    __version__,
    export_daa,
    strategy_names,
)

RunResult = namedtuple("RunResult", "summary trace")
RunResult.__doc__ = "summary: summary.json as a dict; trace: the columns of trace.csv as numpy arrays."
SwarmResult = namedtuple("SwarmResult", "summary trace losses arrivals")
SwarmResult.__doc__ = ("summary: summary.json of the swarm as a dict; trace: the columns of its trace.csv (every "
                       "sample, at most trace_max_aircraft aircraft) as numpy arrays; losses: pairs.csv's columns "
                       "(every pair that lost separation); arrivals: arrivals.csv's (every aircraft; NaN where a "
                       "figure does not apply).")
SweepResult = namedtuple("SweepResult", "records summary intruders")
SweepResult.__doc__ = (
    "records: one row per encounter and strategy (the scalars of encounters.jsonl) as a numpy structured array; "
    "summary: summary.json as a dict; intruders: one row per intruder of each record.")

DEFAULT_MODEL = pathlib.Path("scenarios", "encounters", "default.yaml")


def decide(ownship, intruders, params=None, *, bands=False):
    """One stateless ES decision, as one line of `deconflict decide` (docs/design.md section 6.4).

    ownship: {"position_m": [x, y, z], "velocity_mps": [vx, vy, vz]}; intruders: [{"id", "position_m",
    "velocity_mps"}, ...]; params: {"r_safe_m", "c_r", "mode", ...} or None. Returns the answer as a dict with the
    JSON field names (conflict, alert_threshold_m, intruders, priority, most_urgent, command; with bands=True also
    bands and kinematic_bands, as `deconflict decide --bands`). Raises ValueError "field: what" on bad input.
    """
    return _deconflict.decide(ownship, intruders, params, _flag("bands", bands))


def bands(ownship, intruders, params=None):
    """The bands of one decision state (docs/design.md section 4.12) as numpy arrays.

    Arguments as decide(). Returns {"instantaneous": {...}, "kinematic": {...}}, each {"horizontal_direction":
    {"lower_rad", "upper_rad", "region"}, "horizontal_speed": {"lower_mps", "upper_mps", "region"},
    "vertical_speed": {...mps...}, "altitude": {"lower_m", "upper_m", "region"}}: float64 arrays, one element a
    band, and an array of region names (none, far, mid, near, recovery).
    """
    return _deconflict.bands(ownship, intruders, params)


def read_bands(run_dir):
    """A run's bands.csv (run(..., out=DIR, bands=True)) as numpy columns under the file's names (t_s, manoeuvre,
    dimension, lower, upper, unit, region)."""
    return _deconflict.read_bands(run_dir)


def _whole_number(name, value, minimum, maximum=2**64 - 1):
    """value as an int in [minimum, maximum]; the error names the argument as the caller wrote it (pybind11's own
    would dump the C++ signature)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: expected a whole number, got {value!r}")
    if not minimum <= value <= maximum:
        raise ValueError(f"{name}: must be a whole number in [{minimum}, {maximum}], got {value}")
    return int(value)


def _flag(name, value):
    if not isinstance(value, bool):
        raise TypeError(f"{name}: expected True or False, got {value!r}")
    return value


def _text(name, value):
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected a string, got {value!r}")
    return value


def _number_or_none(name, value):
    if value is not None and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
        raise TypeError(f"{name}: expected a number or None, got {value!r}")
    return value


def _strategy_param_texts(strategy_params):
    """strategy_params={"es-robust": {"tube_sigma_scale": 1.5}} as the CLI's --strategy-param texts
    ("es-robust.tube_sigma_scale=1.5"), read and checked by the same code; None: none."""
    if strategy_params is None:
        return []
    if not isinstance(strategy_params, dict):
        raise TypeError(f"strategy_params: expected a dict of strategy name to a dict of parameters, got "
                        f"{strategy_params!r}")
    texts = []
    for name, params in strategy_params.items():
        if not isinstance(name, str) or not isinstance(params, dict):
            raise TypeError(f"strategy_params: expected a strategy name and a dict of parameters, got {name!r}: "
                            f"{params!r}")
        for key, value in params.items():
            if not isinstance(key, str):
                raise TypeError(f"strategy_params[{name!r}]: expected a parameter name, got {key!r}")
            if isinstance(value, bool):
                text = "true" if value else "false"
            elif isinstance(value, numbers.Real):
                text = repr(float(value))
            elif isinstance(value, str):
                text = value
            else:
                raise TypeError(f"strategy_params[{name!r}][{key!r}]: expected a number, True / False or a word, "
                                f"got {value!r}")
            texts.append(f"{name}.{key}={text}")
    return texts


def run(scenario, strategy=None, *, out=None, report=False, integration="fixed", r_safe_m=None, c_r=None,
        settings=None, force=False, bands=False, strategy_params=None):
    """Flies one scenario as `deconflict run` does; returns RunResult(summary, trace).

    scenario: a scenario YAML, a .daa file, or a dict with a scenario YAML's keys. strategy: a name (default: the
    scenario's, else es), or a Python strategy (a class, built per flight as cls(context), or an object; see
    docs/python.md). out: also write out/trace.csv and out/summary.json (and out/report.html with report=True).
    integration: "fixed" (RK4 at dt_s) or "sweep" (the sweep's). r_safe_m, c_r, settings (a YAML file): for .daa
    files, as --r-safe-m, --c-r, --settings. force: write into out even if it holds another run's or sweep's outputs
    (refused otherwise, as `deconflict run` refuses without --force). bands: also write out/bands.csv, as
    `deconflict run --bands` (read it with read_bands). strategy_params: {"es-robust": {"tube_sigma_scale": 1.5}}
    over the file's strategy_params, as `--strategy-param` (values: numbers, True / False, words). Raises
    ScenarioError "file:line: key: what" on a bad scenario, ValueError "strategy_params STRATEGY.KEY=VALUE: what" on
    a bad parameter.
    """
    if not isinstance(integration, str):
        raise TypeError(f"integration: expected \"fixed\" or \"sweep\", got {integration!r}")
    summary, trace = _deconflict.run(scenario, strategy, out, _flag("report", report), integration,
                                     _number_or_none("r_safe_m", r_safe_m), _number_or_none("c_r", c_r), settings,
                                     _flag("force", force), _flag("bands", bands),
                                     _strategy_param_texts(strategy_params))
    return RunResult(summary, trace)


def swarm(workload, *, agents=16, strategy="es-robust", seed=1, out=None, threads=1, force=False,
          trace_max_aircraft=1000, strategy_params=None, **params):
    """A generated swarm flown as `deconflict swarm` flies it (docs/swarm.md); returns SwarmResult(summary, trace,
    losses, arrivals), each table a dict of numpy columns.

    workload: circle, sphere, flows, corridor or merge. params: the workload's parameters under the names of the
    CLI's options (speed_mps, altitude_m, r_safe_m, radius_m, density_per_km3, band_m, length_m, width_m, flows,
    duration_s, conflict_range_m, max_neighbours). out: also write out/scenario.yaml, summary.json, pairs.csv,
    arrivals.csv and trace.csv; force: even if out holds another run's outputs (refused otherwise, as the CLI refuses
    without --force). trace_max_aircraft: as --trace-max-aircraft (every k-th aircraft beyond it). strategy_params:
    as run's, over the workload's (`--strategy-param`). Raises ValueError on an unknown workload or parameter.
    """
    trace_max_aircraft = _whole_number("trace_max_aircraft", trace_max_aircraft, 0)
    # The counts as whole numbers, the others as numbers, named as written here (the library checks each value's
    # range and bound, naming the parameter; pybind11 would dump the C++ signature).
    for key, value in params.items():
        if key in ("flows", "max_neighbours"):
            params[key] = _whole_number(key, value, 0)
        elif isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"{key}: expected a number, got {value!r}")
    return SwarmResult(*_deconflict.swarm(_text("workload", workload), _whole_number("agents", agents, 2, 2**30),
                                          _text("strategy", strategy), _whole_number("seed", seed, 0), out,
                                          _whole_number("threads", threads, 1, 1024), _flag("force", force),
                                          trace_max_aircraft, params, _strategy_param_texts(strategy_params)))


def report(run_dirs, out, title=""):
    """One self-contained HTML report of saved runs, as `deconflict report` writes it; returns the path written.

    run_dirs: one run directory or a list of them (several runs of a scenario overlay); swarm runs (or one
    directory holding them) give the swarm page (docs/swarm.md section 7); out: the HTML file.
    """
    if isinstance(run_dirs, (str, os.PathLike)):
        run_dirs = [run_dirs]
    if not isinstance(title, str):
        raise TypeError(f"title: expected a string, got {title!r}")
    return _deconflict.report([os.fspath(d) for d in run_dirs], out, title)


def default_model():
    """scenarios/encounters/default.yaml, searched upwards from the current directory, then from this package (the
    build tree's build/python sits in the repository). None when not found."""
    for start in (pathlib.Path.cwd(), pathlib.Path(__file__).resolve().parent):
        for directory in (start, *start.parents):
            candidate = directory / DEFAULT_MODEL
            if candidate.is_file():
                return str(candidate)
    return None


def _structured(columns):
    """A dict of equally long numpy arrays as one structured array, fields in the dict's order."""
    if not columns:
        return np.zeros(0, dtype=[])
    rows = len(next(iter(columns.values())))
    table = np.empty(rows, dtype=[(name, values.dtype) for name, values in columns.items()])
    for name, values in columns.items():
        table[name] = values
    return table


def sweep(model=None, *, encounters=1000, seed=1, strategies=("es", "none"), threads=1, out=None, progress=False,
          force=False, equipage="own", right_of_way=None, strategy_params=None):
    """The Monte Carlo sweep of `deconflict sweep`; returns SweepResult(records, summary, intruders).

    model: an encounter-model YAML (default: scenarios/encounters/default.yaml, found as default_model() finds it).
    strategies: names and Python strategies (classes, or objects when threads == 1), flown on every encounter.
    threads: TBB worker threads; a Python strategy holds the GIL while it decides, so it flies one decision at a
    time while the built-in strategies fly in parallel. out: also write the CLI's files into that directory, block
    by block as the CLI does: Ctrl-C (KeyboardInterrupt) leaves the encounters done there with a summary marked
    incomplete, which `deconflict sweep --resume out` finishes. force: write into out even if it holds another
    run's or sweep's outputs (refused otherwise, as the CLI refuses without --force). strategies: each name once; a
    string is a comma-separated list ("es, none"). equipage: who flies the strategies, as `--equipage`: "own" (the
    ownship alone), "all" (every intruder too; the records then carry the equipped pairs and the summary
    equipped_pairs, as the CLI's), "own,all" (all, with own flown on the same encounters). right_of_way: es's and
    es-robust's rule, as `--right-of-way` ("none", "rules-of-the-air", "id"; None: their default).
    strategy_params: {"es-robust": {"tube_sigma_scale": 1.5}} over the model's strategy_params in every encounter,
    as `--strategy-param` (the summary's strategy_params says what was flown); ValueError
    "strategy_params STRATEGY.KEY=VALUE: what" on a bad one, before anything is flown or written.
    records holds every scalar of an encounters.jsonl line under its name (modes_horizontal for the modes' counts,
    NaN or "" for null), intruders the per-intruder fields with the record's index and strategy.
    """
    if model is None:
        model = default_model()
        if model is None:
            raise FileNotFoundError(f"{DEFAULT_MODEL} not found above {os.getcwd()} or this package; pass model=")
    if not isinstance(strategies, str):
        strategies = list(strategies)
    tables, summary = _deconflict.sweep(model, _whole_number("encounters", encounters, 1),
                                        _whole_number("seed", seed, 0), strategies,
                                        _whole_number("threads", threads, 1, 1024), out, _flag("progress", progress),
                                        _flag("force", force), _text("equipage", equipage),
                                        "" if right_of_way is None else _text("right_of_way", right_of_way),
                                        _strategy_param_texts(strategy_params))
    return SweepResult(_structured(tables.get("", {})), summary, _structured(tables.get("intruders", {})))
