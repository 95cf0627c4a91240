"""deconflict.decide and deconflict.RobustDecider against `deconflict decide`: the same answers, as dicts."""
import json

import pytest

from conftest import cli

OWN = {"position_m": [0, 0, 0], "velocity_mps": [50, 0, 0]}
INTRUDERS = [{"id": "b", "position_m": [3000, 50, 0], "velocity_mps": [-50, 0, 0]}]
PARAMS = {"r_safe_m": 556, "c_r": 0.01, "mode": "auto"}


def test_decide_is_the_services_answer(deconflict):
    line = json.dumps({"ownship": OWN, "intruders": INTRUDERS, "params": PARAMS})
    expected = json.loads(cli("decide", stdin=line + "\n"))
    assert deconflict.decide(OWN, INTRUDERS, PARAMS) == expected
    assert expected["conflict"] is True
    assert deconflict.decide(OWN, INTRUDERS)["alert_threshold_m"] == expected["alert_threshold_m"]  # the defaults


def test_decide_takes_numpy(deconflict):
    import numpy as np  # noqa: PLC0415

    own = {"position_m": np.zeros(3), "velocity_mps": np.array([50.0, 0, 0])}
    assert deconflict.decide(own, INTRUDERS, PARAMS) == deconflict.decide(OWN, INTRUDERS, PARAMS)


def test_bad_decide_raises_field_and_what(deconflict):
    with pytest.raises(ValueError, match=r"^ownship.position_m"):
        deconflict.decide({"position_m": [0, 0], "velocity_mps": [50, 0, 0]}, INTRUDERS)
    with pytest.raises(ValueError, match="r_safe_m"):
        deconflict.decide(OWN, INTRUDERS, {"r_safe_m": -1})
    with pytest.raises(TypeError, match="ownship.position_m"):
        deconflict.decide({"position_m": object(), "velocity_mps": [50, 0, 0]}, INTRUDERS)


def robust_lines():
    """An ownship flying east and an intruder coming head-on, one line a second."""
    for t in range(0, 30):
        own = {"position_m": [50.0 * t, 0, 0], "velocity_mps": [50, 0, 0]}
        b = {"id": "b", "position_m": [4000 - 50.0 * t, 60, 0], "velocity_mps": [-50, 0, 0]}
        yield float(t), own, [b]


def test_robust_session_is_the_services_session(deconflict):
    text = "".join(json.dumps({"t_s": t, "ownship": own, "intruders": b, "params": PARAMS}) + "\n"
                   for t, own, b in robust_lines())
    expected = [json.loads(line) for line in cli("decide", "--strategy", "es-robust", stdin=text).splitlines()]
    session = deconflict.RobustDecider(PARAMS)
    answers = [session.decide(t, own, b) for t, own, b in robust_lines()]
    assert answers == expected
    assert any(a["conflict"] for a in answers)


def test_robust_session_refuses_time_going_back_and_goes_on(deconflict):
    session = deconflict.RobustDecider(PARAMS)
    lines = list(robust_lines())
    session.decide(*lines[0])
    session.decide(*lines[1])
    with pytest.raises(ValueError, match="t_s"):
        session.decide(*lines[0])
    session.decide(*lines[2])  # the bad line changed nothing


def test_bands_are_the_services_as_arrays(deconflict):
    import numpy as np  # noqa: PLC0415

    line = json.dumps({"ownship": OWN, "intruders": INTRUDERS, "params": PARAMS})
    expected = json.loads(cli("decide", "--bands", stdin=line + "\n"))
    assert deconflict.decide(OWN, INTRUDERS, PARAMS, bands=True) == expected
    assert "bands" not in deconflict.decide(OWN, INTRUDERS, PARAMS)
    arrays = deconflict.bands(OWN, INTRUDERS, PARAMS)
    for manoeuvre, key in (("instantaneous", "bands"), ("kinematic", "kinematic_bands")):
        for dim, unit in (("horizontal_direction", "rad"), ("horizontal_speed", "mps"), ("vertical_speed", "mps"),
                          ("altitude", "m")):
            got, want = arrays[manoeuvre][dim], expected[key][dim]
            assert got[f"lower_{unit}"].dtype == np.float64
            assert list(got[f"lower_{unit}"]) == [b[f"lower_{unit}"] for b in want]
            assert list(got[f"upper_{unit}"]) == [b[f"upper_{unit}"] for b in want]
            assert list(got["region"]) == [b["region"] for b in want]
    with pytest.raises(ValueError, match=r"^ownship.position_m"):
        deconflict.bands({"position_m": [0, 0], "velocity_mps": [50, 0, 0]}, INTRUDERS)
