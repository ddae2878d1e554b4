"""The redundancy study from Python: hypotheses, predictions and whole studies against the
command line's outputs; hypotheses written in Python; the GIL, Ctrl-C and memory."""

import _thread
import json
import math
import threading
import time
import tomllib

import numpy as np
import pytest

import wristlab
from conftest import ROOT, cli_error, read_columns, run_cli

DEFAULT = ROOT / "configs" / "thesis-chapter3.toml"


def test_hypotheses_are_the_command_lines():
    _, text, _ = run_cli("hypotheses")
    listed = dict(line.split(None, 1) for line in text.strip().splitlines())
    got = wristlab.hypotheses()
    for name, description in listed.items():
        assert got[name] == description.strip()


def test_predict_is_the_studys_prediction_to_the_last_bit(default_study_cli):
    cli = read_columns(default_study_cli / "predictions.csv")
    config = tomllib.loads(DEFAULT.read_text())
    ts = wristlab.targets(72, 15)
    for name in config["hypotheses"]["run"]:
        rows = np.flatnonzero(cli["hypothesis"] == name)
        for k in (0, 13, 50):  # three targets per hypothesis keep this fast
            row = rows[k]
            got = wristlab.predict(name, "mean", ts[k], config["hypotheses"].get(name, {}))
            assert got["delta_ps_deg"] == cli["delta_ps_deg"][row], name
            assert list(np.degrees(got["posture"])) == pytest.approx(
                [cli["alpha_deg"][row], cli["beta_deg"][row], cli["gamma_deg"][row]], rel=1e-15)
            assert got["pointing_error_deg"] == cli["pointing_error_deg"][row]
            assert got["status"] == cli["status"][row]


def test_predict_refuses_unknown_names_and_options():
    expected_start = "unknown hypothesis 'no_such' (registered: "
    with pytest.raises(ValueError, match=r"^" + expected_start.replace("(", r"\(")):
        wristlab.predict("no_such", "mean", wristlab.Target(0))
    with pytest.raises(ValueError, match="hypotheses.potential_energy.no_such_option"):
        wristlab.predict("potential_energy", "mean", wristlab.Target(0), {"no_such_option": 1})


def test_run_study_is_the_command_line(default_study_cli, tmp_path):
    r = wristlab.run_study(str(DEFAULT.relative_to(ROOT)), out=str(tmp_path))
    cli = read_columns(default_study_cli / "predictions.csv")
    assert set(r.predictions) == set(cli)
    for name, column in cli.items():
        assert np.array_equal(r.predictions[name], column, equal_nan=column.dtype != object), name
    summary = json.loads((default_study_cli / "summary.json").read_text())
    for s in (summary, r.summary):
        s.pop("run")
    assert r.summary == summary
    # The written files are the command line's (but for the run's timing).
    assert (tmp_path / "predictions.csv").read_text() == (default_study_cli / "predictions.csv").read_text()
    assert (tmp_path / "report.md").exists() and (tmp_path / "config.toml").exists()
    # Fits: one row per hypothesis, from the summary.
    fits = r.to_pandas("fits")
    assert list(fits["hypothesis"]) == [h["name"] for h in summary["sweep"][0]["hypotheses"]]
    assert list(fits["amplitude_deg"]) == [h["fit"]["amplitude_deg"] for h in summary["sweep"][0]["hypotheses"]]
    frame = r.to_pandas()
    assert len(frame) == 7 * 72 and frame["delta_ps_deg"].dtype == np.float64


def test_run_study_of_a_dict_is_that_of_the_file(monkeypatch):
    from_file = wristlab.run_study(str(DEFAULT))
    monkeypatch.chdir(DEFAULT.parent)  # the dict's relative paths are relative to the working directory
    from_dict = wristlab.run_study(tomllib.loads(DEFAULT.read_text()))
    for name, column in from_file.predictions.items():
        assert np.array_equal(from_dict.predictions[name], column, equal_nan=column.dtype != object), name
    assert from_dict.summary["sweep"] == from_file.summary["sweep"]


def test_trajectories_are_the_written_file_and_a_variant_runs_beside_its_hypothesis(tmp_path):
    config = {"study": "paths", "output": {"trajectories": ["work", "work_1s"]},
              "targets": {"count": 3},
              "hypotheses": {"run": ["work", "work_1s", "path_length"],
                             "work_1s": {"hypothesis": "work", "duration_s": 1.0}}}
    r = wristlab.run_study(config, out=str(tmp_path))
    written = read_columns(tmp_path / "trajectories.csv")
    assert set(r.trajectories) == set(written)
    for name, column in written.items():
        assert np.array_equal(r.trajectories[name], column), name
    frame = r.to_pandas("trajectories")
    assert set(frame["hypothesis"]) == {"work", "work_1s"}
    # Each movement ends at its prediction's posture, at its own duration.
    for hyp, duration in (("work", 0.5), ("work_1s", 1.0)):
        rows = frame[(frame["hypothesis"] == hyp) & (frame["target_angle_deg"] == 120.0)]
        pred = r.to_pandas().query("hypothesis == @hyp and target_angle_deg == 120.0").iloc[0]
        assert rows["time_s"].iloc[-1] == duration
        assert rows["beta_deg"].iloc[-1] == pytest.approx(pred["beta_deg"], abs=1e-12)
    assert wristlab.run_study({"study": "p", "targets": {"count": 2}, "hypotheses": {"run": ["work"]}}).trajectories is None
    with pytest.raises(ValueError, match="wrote no trajectories"):
        wristlab.run_study({"study": "p", "targets": {"count": 2}, "hypotheses": {"run": ["work"]}}).to_pandas("trajectories")


def test_bad_configs_raise_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('study = "b"\n[targets]\ncount = 0\n[hypotheses]\nrun = ["work"]\n')
    expected = cli_error("run", bad)
    assert expected.startswith(f"{bad}:3:9: ")
    with pytest.raises(ValueError) as e:
        wristlab.run_study(str(bad))
    assert str(e.value) == expected
    # A dict is read as a table (no TOML text): the same message, with "<dict>" for the file.
    with pytest.raises(ValueError) as e:
        wristlab.run_study({"study": "b", "targets": {"count": 0}, "hypotheses": {"run": ["work"]}})
    assert str(e.value) == "<dict>: " + expected[expected.index("key 'targets.count'"):]
    with pytest.raises(ValueError, match="unknown hypothesis 'nope'"):
        wristlab.run_study({"study": "b", "hypotheses": {"run": ["nope"]}})
    with pytest.raises(ValueError, match="cannot be written in TOML"):
        wristlab.run_study({"study": "b", "hypotheses": {"run": [object()]}})


# --- hypotheses written in Python -------------------------------------------------------------

def potential_energy(p, q):
    """Elastic 1/2 q^T K q plus gravitational -g m l (cos a sin g + sin a sin b cos g) [J]
    (docs/model.md), written out here independently of the library."""
    a, b, g = q
    K = np.array(p.K)
    return 0.5 * q @ K @ q - p.g * p.m * p.l * (math.cos(a) * math.sin(g) + math.sin(a) * math.sin(b) * math.cos(g))


def minimize_on_pointing_curve(cost, target, lo=-math.pi / 2, hi=math.pi / 2, scan=361):
    """The posture of least cost among those that point at the target: a scan of PS alpha,
    then golden-section search around the best scanned point (to 1e-12 rad)."""
    def f(alpha):
        try:
            return cost(wristlab.posture_for(target, alpha))
        except ValueError:
            return math.inf
    alphas = np.linspace(lo, hi, scan)
    k = int(np.argmin([f(a) for a in alphas]))
    a, b = alphas[max(k - 1, 0)], alphas[min(k + 1, scan - 1)]
    r = (math.sqrt(5) - 1) / 2
    while b - a > 1e-12:
        c, d = b - r * (b - a), a + r * (b - a)
        if f(c) < f(d):
            b = d
        else:
            a = c
    return wristlab.posture_for(target, (a + b) / 2)


def py_potential_energy(params, target):
    return {"posture": minimize_on_pointing_curve(lambda q: potential_energy(params, q), target),
            "cost": 0.0}


wristlab.register_hypothesis("py_potential_energy", "potential energy, in Python (test)", py_potential_energy)


def test_python_potential_energy_reproduces_the_built_in():
    r = wristlab.run_study({"study": "py", "hypotheses": {"run": ["potential_energy", "py_potential_energy"]}},
                           threads=2)
    p = r.predictions
    built_in = p["delta_ps_deg"][p["hypothesis"] == "potential_energy"]
    mine = p["delta_ps_deg"][p["hypothesis"] == "py_potential_energy"]
    assert len(mine) == 72 and np.all(p["status"] == "ok")
    # Both minimise the same cost on the same curve to ~1e-9 rad in alpha; 1e-6 deg is the
    # issue's bound (and the built-in's own Brent tolerance is 1e-9 deg).
    assert np.max(np.abs(mine - built_in)) < 1e-6
    assert "py_potential_energy" in wristlab.hypotheses()


def test_an_exception_in_a_python_hypothesis_is_that_targets_failure():
    def flaky(params, target):
        if target.angle_deg == 90.0:
            raise ValueError(f"no posture for {target.angle_deg} deg")
        if target.angle_deg == 180.0:
            return {"posture": [0.0, 0.0, 0.0], "status": "bogus"}
        return wristlab.posture_for(target, 0.0)

    wristlab.register_hypothesis("py_flaky", "fails at 90 deg (test)", flaky)
    r = wristlab.run_study({"study": "f", "targets": {"count": 8}, "hypotheses": {"run": ["py_flaky"]}})
    targets = r.summary["sweep"][0]["hypotheses"][0]["targets"]
    assert [t["status"] for t in targets] == ["ok", "ok", "failed", "ok", "failed", "ok", "ok", "ok"]
    assert targets[2]["reason"] == "exception: ValueError: no posture for 90.0 deg"
    assert targets[4]["reason"] == "exception: hypothesis 'py_flaky' returned status 'bogus' (valid: ok, warning, failed)"
    # Delta-PS of a posture is its alpha; the pointing error follows from the posture.
    assert r.predictions["delta_ps_deg"][0] == 0.0 and r.predictions["pointing_error_deg"][0] < 1e-12


def test_registration_refuses_duplicates_unless_replacing():
    wristlab.register_hypothesis("py_twice", "first (test)", lambda p, t: [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="hypothesis 'py_twice' is already registered"):
        wristlab.register_hypothesis("py_twice", "second (test)", lambda p, t: [0.0, 0.0, 0.0])
    wristlab.register_hypothesis("py_twice", "second (test)", lambda p, t: [0.1, 0.0, 0.0], replace=True)
    assert wristlab.hypotheses()["py_twice"] == "second (test)"
    assert wristlab.predict("py_twice", "mean", wristlab.Target(0))["delta_ps_deg"] == pytest.approx(math.degrees(0.1))
    with pytest.raises(ValueError, match="a built-in one"):
        wristlab.register_hypothesis("work", "mine (test)", lambda p, t: [0.0, 0.0, 0.0], replace=True)


# --- the GIL, Ctrl-C, memory ------------------------------------------------------------------

def test_a_built_in_study_releases_the_gil():
    config = {"study": "g", "targets": {"count": 360}, "hypotheses": {"run": ["work", "effort"]}}
    span = {}

    def study():
        span["start"] = time.monotonic()
        wristlab.run_study(config, threads=1)
        span["end"] = time.monotonic()

    worker = threading.Thread(target=study)
    seen = []
    worker.start()
    while worker.is_alive():
        seen.append(time.monotonic())
    worker.join()
    start, end = span["start"], span["end"]
    assert end - start > 0.05, "the study is too short to tell"
    # With the GIL held for the whole run this thread would not run between start and end.
    middle = [t for t in seen if start + 0.25 * (end - start) < t < end - 0.25 * (end - start)]
    assert len(middle) > 100


def test_ctrl_c_interrupts_a_run():
    def slow(params, target):
        time.sleep(0.002)
        return wristlab.posture_for(target, 0.0)

    wristlab.register_hypothesis("py_slow", "sleeps 2 ms a target (test)", slow)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # 3600 targets x 2 ms = 7 s when not interrupted.
        wristlab.run_study({"study": "c", "targets": {"count": 3600}, "hypotheses": {"run": ["py_slow"]}}, threads=2)
    # Stopped within a few progress ticks (0.25 s) of the interrupt.
    assert time.monotonic() - t0 < 3.0
    timer.join()


def resident_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4  # pages of 4 KiB


def test_no_growth_in_memory_over_1000_calls():
    q = np.zeros((1000, 3))
    target = wristlab.Target(30.0)

    def calls(n):
        for _ in range(n):
            wristlab.inverse_dynamics("mean", q, q, q)
            wristlab.predict("potential_energy", "mean", target)
            wristlab.Parameters.from_dict({"K_aa_scale": 2})

    calls(100)  # allocator pools and caches settle first
    before = resident_kib()
    calls(1000)
    growth = resident_kib() - before
    # A leak of one call's output arrays alone (6 x 1000 x 3 doubles = 144 kB) would add 144 MB.
    assert growth < 8 * 1024, f"resident memory grew by {growth} KiB"


def test_predictions_mat_holds_the_columns_of_predictions_csv(tmp_path):
    """[output] mat = true: predictions.mat, read with SciPy, has predictions.csv's columns."""
    scipy_io = pytest.importorskip("scipy.io")
    config = {"study": "mat", "output": {"mat": True}, "targets": {"count": 3},
              "hypotheses": {"run": ["work", "path_length"]}}
    wristlab.run_study(config, out=str(tmp_path))
    csv_columns = read_columns(tmp_path / "predictions.csv")
    mat = scipy_io.loadmat(tmp_path / "predictions.mat")
    assert set(csv_columns) == {k for k in mat if not k.startswith("__")}
    for name, column in csv_columns.items():
        if column.dtype == object:  # text: a cell array of strings
            assert [str(c[0]) if c.size else "" for c in mat[name][:, 0]] == list(column), name
        else:
            assert np.array_equal(mat[name][:, 0], column, equal_nan=True), name
    wristlab.run_study({**config, "output": {}}, out=str(tmp_path / "without"))
    assert not (tmp_path / "without" / "predictions.mat").exists()
