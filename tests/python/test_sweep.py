"""deconflict.sweep against `deconflict sweep`: the records are encounters.jsonl field for field, the summary is
summary.json, and out= writes the CLI's bytes."""
import json

import numpy as np
import pytest

from conftest import MODEL, cli, read_json

STRATEGIES = ["es", "none", "es-robust"]


@pytest.fixture(name="cli_sweep", scope="module")
def cli_sweep_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-sweep")
    cli("sweep", "--model", MODEL, "--encounters", 60, "--seed", 3, "--strategy", ",".join(STRATEGIES), "--out", out)
    return out


def flatten(line):
    """An encounters.jsonl line as the record's fields: nested objects as key_subkey, lists as their length."""
    out = {}
    for key, value in line.items():
        if isinstance(value, dict):
            out.update({f"{key}_{sub}": v for sub, v in value.items()})
        elif isinstance(value, list):
            out[key] = len(value)
        else:
            out[key] = value
    return out


def same(record_value, json_value):
    if json_value is None:
        return record_value == "" or np.isnan(record_value)
    return record_value == json_value


def test_records_and_summary_are_the_clis(deconflict, cli_sweep):
    records, summary, intruders = deconflict.sweep(MODEL, encounters=60, seed=3, strategies=STRATEGIES)
    assert summary == read_json(cli_sweep / "summary.json")
    with open(cli_sweep / "encounters.jsonl", encoding="utf-8") as f:
        lines = [json.loads(line) for line in f]
    assert len(records) == len(lines) == 60 * len(STRATEGIES)
    for record, line in zip(records, lines):
        fields = flatten(line)
        assert set(records.dtype.names) == set(fields)
        for name, value in fields.items():
            assert same(record[name], value), (line["index"], line["strategy"], name)
    expected = [(line["index"], line["strategy"], k, b) for line in lines for k, b in enumerate(line["intruders"])]
    assert len(intruders) == len(expected)
    for row, (index, strategy, k, b) in zip(intruders, expected):
        assert (row["index"], row["strategy"], row["intruder"]) == (index, strategy, k)
        for name, value in b.items():
            assert same(row[name], value), (index, strategy, k, name)
    assert records["loss_of_separation"].dtype == np.bool_
    assert records["index"].dtype == np.int64


def test_out_writes_the_clis_bytes(deconflict, cli_sweep, tmp_path):
    deconflict.sweep(str(MODEL), encounters=60, seed=3, strategies=",".join(STRATEGIES), out=tmp_path)
    for name in ("encounters.jsonl", "summary.json", "summary.md", "encounter_model.yaml"):
        assert (tmp_path / name).read_bytes() == (cli_sweep / name).read_bytes(), name


def test_threads_change_nothing(deconflict):
    one, s1, _ = deconflict.sweep(MODEL, encounters=30, seed=9, strategies=["es", "none"], threads=1)
    two, s2, _ = deconflict.sweep(MODEL, encounters=30, seed=9, strategies=["es", "none"], threads=2)
    assert s1 == s2
    assert one.tobytes() == two.tobytes()


def test_default_model_is_found(deconflict):
    records, _, _ = deconflict.sweep(encounters=2, strategies=["none"])
    assert len(records) == 2


def test_bad_sweeps_raise(deconflict, tmp_path):
    with pytest.raises(ValueError, match="unknown strategy"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es", "nope"])
    with pytest.raises(ValueError):
        deconflict.sweep(MODEL, encounters=0, strategies=["es"])
    bad = tmp_path / "model.yaml"
    bad.write_text(MODEL.read_text() + "\nno_such_key: 1\n")
    with pytest.raises(deconflict.ScenarioError, match=f"^{bad}:\\d+: no_such_key"):
        deconflict.sweep(bad, encounters=2, strategies=["es"])
