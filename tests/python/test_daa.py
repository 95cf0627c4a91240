"""DAIDALUS files from Python: run() flies a .daa as `deconflict run FILE.daa` does, export_daa() writes what
`deconflict export-daa` writes, and a malformed file raises the CLI's file:line: column: what."""
import pytest

from conftest import HEAD_ON, cli, read_json


def test_daa_run_is_the_clis(deconflict, tmp_path):
    cli("run", HEAD_ON, "--strategy", "es", "--r-safe-m", 500, "--c-r", 0.02, "--out", tmp_path / "cli")
    summary, trace = deconflict.run(HEAD_ON, "es", r_safe_m=500, c_r=0.02, out=tmp_path / "py")
    assert summary == read_json(tmp_path / "cli" / "summary.json")
    assert summary["r_safe_m"] == 500.0 and not summary["loss_of_separation"]
    assert set(trace["id"]) == {"Ownship", "Intruder"}
    assert (tmp_path / "py" / "trace.csv").read_bytes() == (tmp_path / "cli" / "trace.csv").read_bytes()


def test_export_daa_is_the_clis(deconflict, tmp_path):
    cli("run", HEAD_ON, "--strategy", "es", "--out", tmp_path / "run")
    cli("export-daa", tmp_path / "run", "-o", tmp_path / "cli.daa")
    written = deconflict.export_daa(tmp_path / "run", tmp_path / "py.daa")
    assert written == str(tmp_path / "py.daa")
    assert (tmp_path / "py.daa").read_bytes() == (tmp_path / "cli.daa").read_bytes()
    assert deconflict.export_daa(tmp_path / "run") == str(tmp_path / "run" / "head_on.daa")
    # Read back and flown with none: the plan is now the path es flew.
    flown, _ = deconflict.run(tmp_path / "py.daa", "none")
    assert flown["d_min_m"] == pytest.approx(read_json(tmp_path / "run" / "summary.json")["d_min_m"], abs=1.0)


def test_malformed_daa_raises_file_line_column_what(deconflict, tmp_path):
    bad = tmp_path / "bad.daa"
    bad.write_text(HEAD_ON.read_text().replace("[ft]", "[furlong]"))
    with pytest.raises(deconflict.ScenarioError, match=f"^{bad}:4: alt: unknown unit '\\[furlong\\]'"):
        deconflict.run(bad)
    with pytest.raises(ValueError, match="for .daa files"):
        deconflict.run(HEAD_ON.parent.parent / "paper" / "case1.yaml", r_safe_m=500)
    settings = tmp_path / "settings.yaml"
    settings.write_text("avoidance:\n  r_safe_m: -5\n")
    with pytest.raises(deconflict.ScenarioError, match=f"^{settings}:2: avoidance.r_safe_m:"):
        deconflict.run(HEAD_ON, settings=settings)
