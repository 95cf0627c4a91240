"""deconflict.swarm against `deconflict swarm`: the same summary and the same trace, and the trace's columns."""
import pytest

from conftest import cli, read_json, read_trace


def test_swarm_is_the_command(deconflict, tmp_path):
    cli("swarm", "circle", "--agents", "6", "--strategy", "es", "--out", str(tmp_path / "cli"))
    result = deconflict.swarm("circle", agents=6, strategy="es", out=tmp_path / "py")
    files = read_json(tmp_path / "cli" / "summary.json")
    for key in ("aircraft", "min_separation_m", "los_pairs", "nmac_pairs", "arrived", "not_arrived", "flight_hours",
                "los_per_flight_hour", "mean_extra_distance_m", "mean_extra_time_s", "decisions", "pairs"):
        assert result.summary[key] == files[key], key
    assert (tmp_path / "py" / "scenario.yaml").read_text() == (tmp_path / "cli" / "scenario.yaml").read_text()
    csv = read_trace(tmp_path / "cli" / "trace.csv")
    trace = result.trace
    assert list(trace) == list(csv)
    assert len(trace["t_s"]) == len(csv["t_s"]) == 6 * (int(files["simulated_s"]) + 1)
    assert [f"{v:.3f}" for v in trace["x_m"]] == csv["x_m"]
    assert list(trace["id"]) == csv["id"]


def test_swarm_without_out_counts_every_pair_of_a_blind_circle(deconflict):
    result = deconflict.swarm("circle", agents=5, strategy="none", radius_m=2500.0)
    assert result.summary["los_pairs"] == 10 and result.summary["arrived"] == 5
    assert set(result.trace["id"]) == {f"u{i}" for i in range(5)}


def test_swarm_refuses_unknown_parameters_and_workloads(deconflict):
    with pytest.raises(ValueError, match="unknown parameter 'radius'"):
        deconflict.swarm("circle", agents=4, radius=3.0)
    with pytest.raises(ValueError, match="unknown swarm workload 'spiral'"):
        deconflict.swarm("spiral", agents=4)


def test_swarm_returns_its_losses_and_arrivals_as_the_files_have_them(deconflict, tmp_path):
    result = deconflict.swarm("flows", agents=30, strategy="none", density_per_km3=30.0, duration_s=90.0,
                              out=tmp_path / "flows", trace_max_aircraft=10)
    assert set(result.trace["id"]) == {f"u{i}" for i in range(0, 30, 3)}  # every 3rd of 30
    pairs = read_trace(tmp_path / "flows" / "pairs.csv")
    losses = result.losses
    assert result.summary["los_pairs"] > 0
    assert len(losses["a"]) == len(pairs["a"])
    assert list(losses["a"]) == pairs["a"] and list(losses["kind"]) == pairs["kind"]
    assert [f"{v:.3f}" for v in losses["d_min_m"]] == pairs["d_min_m"]
    assert [bool(int(v)) for v in pairs["nmac"]] == list(losses["nmac"])
    assert (losses["d_min_m"] < result.summary["r_safe_m"]).all()
    files = read_trace(tmp_path / "flows" / "arrivals.csv")
    arrivals = result.arrivals
    assert list(arrivals["id"]) == files["id"] == [f"u{i}" for i in range(30)]
    assert int(arrivals["arrived"].sum()) == result.summary["arrived"]
    assert [f"{v:.3f}" if v == v else "" for v in arrivals["arrival_s"]] == files["arrival_s"]
    assert abs(arrivals["flight_s"].sum() / 3600.0 - result.summary["flight_hours"]) < 1e-6
    assert result.summary["workload"]["density_per_km3"] == 30.0


def test_swarm_refuses_a_bad_trace_max_aircraft(deconflict):
    with pytest.raises(TypeError, match="trace_max_aircraft: expected a whole number"):
        deconflict.swarm("circle", agents=4, trace_max_aircraft=2.5)


def test_report_of_swarm_runs_is_the_swarm_page(deconflict, tmp_path):
    deconflict.swarm("circle", agents=4, strategy="es", out=tmp_path / "study" / "es")
    deconflict.swarm("circle", agents=4, strategy="none", out=tmp_path / "study" / "none")
    page = deconflict.report(tmp_path / "study", tmp_path / "study.html")
    cli("report", tmp_path / "study", "-o", tmp_path / "cli.html")
    html = (tmp_path / "study.html").read_text()
    assert '"kind":"swarm"' in html
    assert html == (tmp_path / "cli.html").read_text()
    assert page == str(tmp_path / "study.html")


# Once seed=-1 and max_neighbours=-1 dumped pybind11's C++ signature, threads=0 and 2000 flew, and a NaN altitude or
# a 1e9 m/s speed was refused by "Scenario::validate: ownship.position_m = ..." (a library function, not the argument).
@pytest.mark.parametrize("kwargs, error, message", [
    (dict(seed=-1), ValueError, r"seed: must be a whole number in \[0, "),
    (dict(seed=2.5), TypeError, "seed: expected a whole number, got 2.5"),
    (dict(threads=0), ValueError, r"threads: must be a whole number in \[1, 1024\], got 0"),
    (dict(threads=2000), ValueError, r"threads: must be a whole number in \[1, 1024\], got 2000"),
    (dict(agents=1), ValueError, r"agents: must be a whole number in \[2, "),
    (dict(max_neighbours=-1), ValueError, r"max_neighbours: must be a whole number in \[0, "),
    (dict(radius_m="far"), TypeError, "radius_m: expected a number, got 'far'"),
    (dict(altitude_m=float("nan")), ValueError, "swarm workload: altitude_m = nan must be a finite number"),
    (dict(speed_mps=1e9), ValueError, "swarm workload: speed_mps: speed 1e\\+09 m/s exceeds the bound 1000 m/s"),
    (dict(r_safe_m=0.0), ValueError, "swarm workload: r_safe_m = 0 must be a finite number > 0"),
    (dict(duration_s=-1.0), ValueError, "swarm workload: duration_s = -1 must be a finite number >= 0"),
])
def test_swarm_refuses_bad_numbers_naming_the_argument(deconflict, kwargs, error, message):
    args = dict(agents=4, strategy="none")
    args.update(kwargs)
    with pytest.raises(error, match=message) as caught:
        deconflict.swarm("circle", **args)
    assert "::" not in str(caught.value)
