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


@pytest.fixture(name="cli_reciprocal", scope="module")
def cli_reciprocal_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-reciprocal")
    cli("sweep", "--model", MODEL, "--encounters", 20, "--seed", 4, "--strategy", "es,orca", "--equipage", "own,all",
        "--right-of-way", "rules-of-the-air", "--out", out)
    return out


def test_equipage_all_is_the_clis(deconflict, cli_reciprocal, tmp_path):
    # The summary (its equipage and equipped_pairs per strategy, the own-against-all table's figures) and every
    # line, the equipped pairs included, are those of `deconflict sweep --equipage own,all`; out= writes its bytes.
    records, summary, _ = deconflict.sweep(MODEL, encounters=20, seed=4, strategies="es,orca", equipage="own,all",
                                           right_of_way="rules-of-the-air", out=tmp_path)
    expected = read_json(cli_reciprocal / "summary.json")
    assert summary == expected
    assert summary["equipage"] == "own,all"
    assert summary["right_of_way"] == "rules-of-the-air"
    assert [s["strategy"] for s in summary["per_strategy"]] == ["es", "orca", "none"]
    assert all("equipped_pairs" in s and "own" in s for s in summary["per_strategy"])
    for name in ("encounters.jsonl", "summary.json", "summary.md"):
        assert (tmp_path / name).read_bytes() == (cli_reciprocal / name).read_bytes(), name
    with open(cli_reciprocal / "encounters.jsonl", encoding="utf-8") as f:
        lines = [flatten(json.loads(line)) for line in f]
    assert len(records) == len(lines) == 20 * 3
    for record, line in zip(records, lines):
        assert set(records.dtype.names) == set(line)
        for name, value in line.items():
            assert same(record[name], value), (line["index"], line["strategy"], name)
    assert records["equipped_pairs"].sum() > 0
    assert set(records["equipage"]) == {"all"}


def test_equipage_own_is_the_default_and_bad_equipages_raise(deconflict):
    default, s_default, _ = deconflict.sweep(MODEL, encounters=4, seed=2, strategies=["es"])
    own, s_own, _ = deconflict.sweep(MODEL, encounters=4, seed=2, strategies=["es"], equipage="own")
    assert s_default == s_own and "equipage" not in s_own
    assert default.tobytes() == own.tobytes()
    assert "equipped_pairs" not in own.dtype.names
    with pytest.raises(ValueError, match="^equipage: 'everyone' is not own, all or own,all$"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es"], equipage="everyone")
    with pytest.raises(TypeError, match="^equipage: expected a string"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es"], equipage=1)
    with pytest.raises(ValueError, match="clairvoyant cannot fly every aircraft"):
        deconflict.sweep(MODEL, encounters=2, strategies=["clairvoyant"], equipage="all")
    with pytest.raises(ValueError, match="right_of_way"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es"], equipage="all", right_of_way="left")
