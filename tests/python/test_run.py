"""deconflict.run against `deconflict run`: the same summary, the same trace, on the paper's seven cases."""
import json

import numpy as np
import pytest

from conftest import PAPER, SOURCE, cli, read_json, read_trace


def as_csv_field(value, decimals):
    """A number as trace.csv prints it: fixed decimals, and 0 below half the last digit (never "-0.000")."""
    if np.isnan(value):
        return ""
    if abs(value) < 0.5 * 10.0**-decimals:
        value = 0.0
    return f"{value:.{decimals}f}"


def assert_trace_is_the_files(trace, csv):
    assert list(trace) == list(csv)  # the same columns in the same order
    for name, fields in csv.items():
        column = trace[name]
        assert len(column) == len(fields), name
        if column.dtype.kind in "iu":
            assert [str(v) for v in column] == fields, name
        elif column.dtype.kind == "U":
            assert list(column) == fields, name
        else:
            # Digits after the point; a whole-number column (alert_level) has none.
            decimals = next(len(f.split(".")[1]) if "." in f else 0 for f in fields if f)
            assert [as_csv_field(v, decimals) for v in column] == fields, name


@pytest.mark.parametrize("case", range(1, 8))
def test_paper_case_matches_the_cli(deconflict, tmp_path, case):
    scenario = PAPER / f"case{case}.yaml"
    cli("run", scenario, "--out", tmp_path / "cli")
    summary, trace = deconflict.run(scenario)
    assert summary == read_json(tmp_path / "cli" / "summary.json")
    assert_trace_is_the_files(trace, read_trace(tmp_path / "cli" / "trace.csv"))


def test_out_writes_the_clis_bytes(deconflict, tmp_path):
    scenario = PAPER / "case2.yaml"
    cli("run", scenario, "--strategy", "fftc", "--out", tmp_path / "cli")
    deconflict.run(scenario, "fftc", out=tmp_path / "py", report=True)
    for name in ("trace.csv", "summary.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "py" / "report.html").stat().st_size > 0


def test_sweep_integration_matches_the_cli(deconflict, tmp_path):
    scenario = PAPER / "case3.yaml"
    cli("run", scenario, "--integration", "sweep", "--out", tmp_path / "cli")
    summary, _ = deconflict.run(scenario, integration="sweep")
    assert summary == read_json(tmp_path / "cli" / "summary.json")


def scenario_dict():
    """A small scenario as a dict with a scenario YAML's keys."""
    return {
        "name": "dict_case",
        "duration_s": 60,
        "dt_s": 0.01,
        "t_sam_s": 1,
        "avoidance": {"r_safe_m": 400, "c_r": 0.02},
        "ownship": {"id": "a", "position_m": [0, 0, 100], "velocity_mps": [50, 0, 0]},
        "intruders": [{"id": "b", "position_m": [3000, 80, 100], "velocity_mps": [-50, 0, 0]}],
    }


def test_dict_is_the_same_scenario_as_its_file(deconflict, tmp_path):
    path = tmp_path / "dict_case.yaml"
    path.write_text(json.dumps(scenario_dict(), indent=2))  # JSON is YAML
    cli("run", path, "--out", tmp_path / "cli")
    summary, trace = deconflict.run(scenario_dict())
    assert summary == read_json(tmp_path / "cli" / "summary.json")
    assert_trace_is_the_files(trace, read_trace(tmp_path / "cli" / "trace.csv"))
    assert set(trace["id"]) == {"a", "b"}


def test_bad_file_raises_the_clis_message(deconflict, tmp_path):
    path = tmp_path / "bad.yaml"
    text = (PAPER / "case1.yaml").read_text().replace("r_safe_m: 556", "r_safe_m: -556")
    assert text != (PAPER / "case1.yaml").read_text()
    path.write_text(text)
    line = next(n for n, row in enumerate(text.splitlines(), 1) if "r_safe_m: -556" in row)
    with pytest.raises(deconflict.ScenarioError, match=f"^{path}:{line}: avoidance.r_safe_m: "):
        deconflict.run(path)
    with pytest.raises(ValueError):  # ScenarioError is a ValueError
        deconflict.run(path)


def test_bad_dict_raises_with_the_line_of_its_key(deconflict):
    bad = scenario_dict()
    bad["avoidance"]["c_r"] = "much"
    with pytest.raises(deconflict.ScenarioError, match=r"^<dict>:\d+: avoidance.c_r: ") as error:
        deconflict.run(bad)
    line = int(str(error.value).split(":")[1])
    assert '"c_r": "much"' in json.dumps(bad, indent=2).splitlines()[line - 1]
    bad = scenario_dict()
    bad["colour"] = "red"
    with pytest.raises(deconflict.ScenarioError, match="colour"):
        deconflict.run(bad)


def test_bad_arguments_raise(deconflict):
    with pytest.raises(ValueError, match="unknown strategy|strategy"):
        deconflict.run(PAPER / "case1.yaml", "no-such-strategy")
    with pytest.raises(ValueError, match="integration"):
        deconflict.run(PAPER / "case1.yaml", integration="euler")
    with pytest.raises(TypeError):
        deconflict.run(42)
    with pytest.raises(deconflict.ScenarioError, match="^no/such/file.yaml: cannot open the file"):
        deconflict.run("no/such/file.yaml")


def test_bands_writes_the_clis_bands_csv(deconflict, tmp_path):
    scenario = SOURCE / "scenarios" / "daa" / "head_on.daa"
    cli("run", scenario, "--bands", "--out", tmp_path / "cli")
    deconflict.run(scenario, out=tmp_path / "py", bands=True)
    assert (tmp_path / "py" / "bands.csv").read_bytes() == (tmp_path / "cli" / "bands.csv").read_bytes()
    columns = deconflict.read_bands(tmp_path / "py")
    assert set(columns) == {"t_s", "manoeuvre", "dimension", "lower", "upper", "unit", "region"}
    assert len(columns["t_s"]) == len((tmp_path / "cli" / "bands.csv").read_text().splitlines()) - 1
    assert set(columns["manoeuvre"]) == {"instantaneous", "kinematic"}
    with pytest.raises(ValueError, match="bands=True needs out=DIR"):
        deconflict.run(scenario, bands=True)
