"""strategy_params= of deconflict.sweep, swarm and run against the CLI's --strategy-param: the same entries read by
the same code, the same bytes out, and the CLI's refusals as ValueError naming strategy_params and the entry."""
import pytest

from conftest import MODEL, PAPER, cli, read_json

K = {"es-robust": {"tube_sigma_scale": 1.5}}


def test_sweep_strategy_params_are_the_clis_option(deconflict, tmp_path):
    # Noisy sensing, where the tube's k changes the flights (the default model's own sensing is perfect).
    model = tmp_path / "adsb-poor.yaml"
    model.write_text(MODEL.read_text(encoding="utf-8") + "sensing: {preset: adsb-poor}\n", encoding="utf-8")
    _, summary, _ = deconflict.sweep(model, encounters=20, seed=2, strategies=["es-robust"], strategy_params=K,
                                     out=tmp_path / "py")
    assert summary["strategy_params"] == K
    default, _, _ = deconflict.sweep(model, encounters=20, seed=2, strategies=["es-robust"])
    flown, _, _ = deconflict.sweep(model, encounters=20, seed=2, strategies=["es-robust"], strategy_params=K)
    assert default.tobytes() != flown.tobytes()  # the tube's k reached the strategy
    cli("sweep", "--model", model, "--encounters", 20, "--seed", 2, "--strategy", "es-robust", "--strategy-param",
        "es-robust.tube_sigma_scale=1.5", "--out", tmp_path / "cli")
    for name in ("encounters.jsonl", "summary.json", "summary.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_swarm_and_run_take_them(deconflict, tmp_path):
    swarm = deconflict.swarm("circle", agents=4, strategy="es-robust", strategy_params={"es-robust": {"hysteresis_m": 10}},
                             out=tmp_path / "swarm")
    assert swarm.summary["strategy_params"] == {"es-robust": {"hysteresis_m": 10.0}}
    cli("swarm", "circle", "--agents", 4, "--strategy", "es-robust", "--strategy-param", "es-robust.hysteresis_m=10",
        "--out", tmp_path / "swarm-cli")
    assert (tmp_path / "swarm" / "scenario.yaml").read_bytes() == (tmp_path / "swarm-cli" / "scenario.yaml").read_bytes()
    run = deconflict.run(PAPER / "case1.yaml", "mvp", strategy_params={"mvp": {"heading_only": True, "lookahead_s": 120}},
                         out=tmp_path / "run")
    cli("run", PAPER / "case1.yaml", "--strategy", "mvp", "--strategy-param", "mvp.heading_only=true",
        "--strategy-param", "mvp.lookahead_s=120", "--out", tmp_path / "run-cli")
    assert run.summary["strategy_params"] == {"mvp": {"heading_only": True, "lookahead_s": 120.0}}
    assert read_json(tmp_path / "run" / "summary.json") == read_json(tmp_path / "run-cli" / "summary.json")


def test_bad_entries_raise_naming_them_and_write_nothing(deconflict, tmp_path):
    with pytest.raises(ValueError, match=r"^strategy_params es-robust\.tube_sigma_scale=-1\.0: -1 must be >= 0$"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es-robust"], strategy_params={"es-robust": {"tube_sigma_scale": -1}},
                         out=tmp_path / "bad")
    assert not (tmp_path / "bad").exists()
    with pytest.raises(ValueError, match=r"^strategy_params es-robust\.tube_k=1\.0: unknown parameter 'tube_k' \(known: "):
        deconflict.swarm("circle", agents=4, strategy_params={"es-robust": {"tube_k": 1}})
    with pytest.raises(ValueError, match=r"^strategy_params zigzag\.k=1\.0: unknown strategy 'zigzag'"):
        deconflict.run(PAPER / "case1.yaml", strategy_params={"zigzag": {"k": 1}})
    with pytest.raises(ValueError, match=r"^strategy_params es\.right_of_way=id disagrees with right_of_way none$"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es"], right_of_way="none",
                         strategy_params={"es": {"right_of_way": "id"}})
    with pytest.raises(TypeError, match=r"^strategy_params\['es-robust'\]\['tube_sigma_scale'\]: expected a number"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es-robust"], strategy_params={"es-robust": {"tube_sigma_scale": [1]}})
    with pytest.raises(TypeError, match=r"^strategy_params: expected a dict"):
        deconflict.sweep(MODEL, encounters=2, strategies=["es-robust"], strategy_params=["es-robust.tube_sigma_scale=1"])
