"""The tool, the orthosis and the tremor analyses from Python, against the command line."""

import numpy as np
import pytest

import wristlab
from conftest import read_columns, run_cli


def test_a_tool_survives_dicts_pickles_and_with_values():
    p = wristlab.Parameters.from_dict(
        {"preset": "male", "tool": {"mass_kg": 0.2, "com_m": [0.0, -0.1, 0.0]}, "orthosis": {"K_bb": 0.3}})
    d = p.to_dict()
    assert d["tool.mass_kg"] == 0.2 and d["tool.com_y_m"] == -0.1 and d["orthosis.K_bb"] == 0.3
    assert "tool.mass_kg" not in wristlab.Parameters.preset("male").to_dict()  # no tool, no entries
    assert wristlab.Parameters.from_dict(d) == p
    heavier = p.with_values(**{"tool.mass_kg": 0.4})
    assert heavier.to_dict()["tool.mass_kg"] == 0.4 and heavier != p
    import pickle
    assert pickle.loads(pickle.dumps(p)) == p
    with pytest.raises(ValueError, match="tool.mass_kg = -1 must not be negative"):
        wristlab.Parameters.from_dict({"tool": {"mass_kg": -1}})


def test_modes_are_the_command_lines(tmp_path):
    out = tmp_path / "modes.csv"
    run_cli("modes", "--params", "female", "--posture-deg", "30,-20,10", "--output", out)
    cli = read_columns(out)
    m = wristlab.modes("female", [30, -20, 10])
    # Both print 17 significant digits of the same double: equal to the last bit.
    np.testing.assert_array_equal(m["natural_frequency_hz"], cli["natural_frequency_hz"])
    np.testing.assert_array_equal(m["shape"][:, 1], cli["shape_beta"])
    assert list(m["kind"]) == list(cli["kind"])


def test_frequency_response_is_the_command_lines(tmp_path):
    out = tmp_path / "fr.csv"
    run_cli("frequency-response", "--posture-deg", "10,0,-5", "--from-hz", "1", "--to-hz", "10", "--points", "4",
            "--output", out)
    cli = read_columns(out)
    f = np.unique(cli["frequency_hz"])
    r = wristlab.frequency_response("mean", [10, 0, -5], f)
    rows = [(k, i, o) for k in range(4) for i in range(3) for o in range(4)]
    mag = np.array([abs(r["joint"][k, o, i]) if o < 3 else r["pointing"][k, i] for k, i, o in rows])
    np.testing.assert_allclose(mag * 180 / np.pi, cli["magnitude_deg_per_nm"], rtol=1e-14)
    with pytest.raises(ValueError, match="finite and positive"):
        wristlab.frequency_response("mean", [0, 0, 0], [1.0, -2.0])
    with pytest.raises(ValueError, match="beyond"):
        wristlab.modes("mean", [0, 100, 0])


def test_tremor_follows_the_linear_prediction_for_a_small_sinusoid():
    # 1e-3 N m at 6 Hz: the nonlinear terms are second order in ~1e-3 rad (0.2 % here).
    s = wristlab.simulate_tremor("mean", [0, 10, 0], [0.0, 1e-3, 0.0], frequency_hz=6.0, duration=1.0,
                                 transient=3.0, dt=1 / 600)
    h = wristlab.frequency_response("mean", [0, 10, 0], [6.0])["joint"][0]
    np.testing.assert_allclose(s["joint_peak"][1], abs(h[1, 1]) * 1e-3, rtol=0.01)
    with pytest.raises(ValueError, match="band_hz"):
        wristlab.simulate_tremor("mean", band_hz=(12, 4))


# The mean hand with a 0.7 kg point tool 10 cm out: past the collapse, neutral is not stable.
COLLAPSED = wristlab.Parameters.from_dict({"preset": "mean", "tool": {"mass_kg": 0.7, "com_m": [0.0, -0.1, 0.0]}})


def test_an_unstable_rest_is_refused_or_warned_as_on_the_command_line():
    m = wristlab.modes(COLLAPSED)
    assert "unstable" in list(m["kind"]) and not m["stable"] and m["static_stiffness_min_nm_per_rad"] < 0
    assert wristlab.modes("mean")["stable"]
    with pytest.raises(ValueError, match=r"\(0.00, 0.00, 0.00\) deg is not a stable equilibrium.*allow_unstable=True"):
        wristlab.frequency_response(COLLAPSED, [0, 0, 0], [1.0, 6.0])
    with pytest.warns(RuntimeWarning, match="not a stable equilibrium"):
        r = wristlab.frequency_response(COLLAPSED, [0, 0, 0], [1.0, 6.0], allow_unstable=True)
    assert not r["stable"] and r["joint"].shape == (2, 3, 3)
    with pytest.raises(ValueError, match="not a stable equilibrium"):
        wristlab.simulate_tremor(COLLAPSED, duration=2.0, transient=1.0)
    with pytest.warns(RuntimeWarning) as caught:
        s = wristlab.simulate_tremor(COLLAPSED, duration=2.0, transient=1.0, allow_unstable=True)
    assert any("not a steady state" in str(w.message) for w in caught)
    assert not s["steady_state"] and s["growth"] > 2
    steady = wristlab.simulate_tremor("mean", duration=2.0, transient=3.0)
    assert steady["steady_state"] and abs(steady["growth"] - 1) < 0.005 and steady["offset"] < 0.01
