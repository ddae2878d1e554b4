"""The notebooks of examples/notebooks/, executed as a reader would (nbclient, the python3
kernel), each under a minute, their numbers checked against the command line's outputs (or, for
the hypothesis of one's own, against the function called directly). The repository keeps them
with outputs stripped, exactly as scripts/make_notebooks.py writes them."""

import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ROOT, read_columns, run_cli

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOKS = ROOT / "examples" / "notebooks"
# The limit for one notebook, kernel start included.
MINUTE = 60.0
# Each notebook's time, for CI's log (.ci/run prints it).
TIMES = (pathlib.Path(os.environ["WRISTLAB_BUILD_DIR"]) / "notebook-times.txt") if "WRISTLAB_BUILD_DIR" in os.environ else None
if TIMES is not None and TIMES.exists():
    TIMES.unlink()


def execute(name, out):
    """Executes notebook `name` with its outputs written into `out`; returns (notebook, seconds)."""
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    env = {"WRISTLAB_NOTEBOOK_OUT": str(out), "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        start = time.monotonic()
        nbclient.NotebookClient(nb, timeout=int(MINUTE), kernel_name="python3",
                                resources={"metadata": {"path": str(out)}}).execute()
        seconds = time.monotonic() - start
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    print(f"notebook {name}: {seconds:.1f} s")
    if TIMES is not None:
        with open(TIMES, "a") as f:
            f.write(f"notebook {name}: {seconds:.1f} s\n")
        # The executed notebook, for the documentation site (scripts/docs shows it with its
        # outputs instead of the stripped one): the notebooks run once.
        executed = TIMES.parent / "notebooks-executed"
        executed.mkdir(exist_ok=True)
        nbformat.write(nb, executed / name)
    assert seconds < MINUTE, f"{name} took {seconds:.1f} s"
    return nb, seconds


def images(nb):
    return sum(1 for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
               if "image/png" in o.get("data", {}))


def test_repository_keeps_the_notebooks_stripped_as_written():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_notebooks.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for path in NOTEBOOKS.glob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None, path.name


def test_chapter3_study_gives_the_command_lines_fits_and_verdicts(tmp_path, default_study_cli):
    nb, _ = execute("chapter3-study.ipynb", tmp_path)
    assert images(nb) >= 1
    got = json.loads((tmp_path / "results.json").read_text())
    cli = json.loads((default_study_cli / "summary.json").read_text())
    hypotheses = cli["sweep"][0]["hypotheses"]
    assert sorted(got["fits"]) == sorted(h["name"] for h in hypotheses)
    for h in hypotheses:
        # The same core on the same config: equal to the last bit (JSON keeps 17 digits).
        for key in ("amplitude_deg", "frequency_cycles_per_rev", "phase_deg"):
            assert got["fits"][h["name"]][key] == h["fit"][key], (h["name"], key)
        v = h["verdict"]
        assert got["verdicts"][h["name"]] == [v["frequency"], v["amplitude"], v["phase"]]
    assert (tmp_path / "thesis-chapter3" / "report.html").exists()


def test_own_hypothesis_predicts_what_its_function_returns(tmp_path):
    nb, _ = execute("own-hypothesis.ipynb", tmp_path)
    assert images(nb) >= 1
    got = json.loads((tmp_path / "results.json").read_text())
    # The study's Delta-PS of the Python hypothesis is the function's own posture's alpha at
    # each of the 72 targets: the study only stores it (degrees from radians, 17 digits).
    assert len(got["direct_delta_ps_deg"]) == 72
    np.testing.assert_allclose(got["study_delta_ps_deg"], got["direct_delta_ps_deg"], rtol=0, atol=1e-12)
    # The built-in hypothesis beside it is the command line's.
    config = tmp_path / "pe.toml"
    config.write_text('study = "pe"\n[hypotheses]\nrun = ["potential_energy"]\n')
    run_cli("run", config, "--no-plots", "--out", tmp_path / "pe")
    fit = json.loads((tmp_path / "pe" / "summary.json").read_text())["sweep"][0]["hypotheses"][0]["fit"]
    assert got["potential_energy"] == [fit["amplitude_deg"], fit["phase_deg"]]


def test_chapter2_torques_of_a_recording_are_the_command_lines(tmp_path):
    nb, _ = execute("chapter2-torques.ipynb", tmp_path)
    assert images(nb) >= 1
    got = json.loads((tmp_path / "results.json").read_text())
    run_cli("analyze-torques", "--recording", got["recording"], "--params", "mean", "--out", tmp_path / "cli")
    cli = read_columns(tmp_path / "cli" / "movements.csv")
    mine = read_columns(tmp_path / "torques" / "movements.csv")
    assert len(next(iter(cli.values()))) >= 1, "the recording's movement was not detected"
    assert sorted(cli) == sorted(mine)
    for name, column in cli.items():
        if column.dtype == object:
            assert list(column) == list(mine[name]), name
        else:
            np.testing.assert_array_equal(column, mine[name], err_msg=name)


def test_tremor_orthosis_modes_are_the_command_lines(tmp_path):
    nb, _ = execute("tremor-orthosis.ipynb", tmp_path)
    assert images(nb) >= 1
    got = json.loads((tmp_path / "results.json").read_text())
    _, _, _ = run_cli("modes", "--params", "mean", "--output", tmp_path / "modes.csv")
    assert got["natural_frequency_hz"] == list(read_columns(tmp_path / "modes.csv")["natural_frequency_hz"])
    b = got["chosen_damping"]
    params = tmp_path / "braced.toml"
    params.write_text(f'preset = "mean"\n[orthosis]\nB_aa = {b!r}\nB_bb = {b!r}\nB_gg = {b!r}\n')
    run_cli("modes", "--params", params, "--output", tmp_path / "braced.csv")
    assert got["braced_natural_frequency_hz"] == list(read_columns(tmp_path / "braced.csv")["natural_frequency_hz"])
    # The choice: the first damping of the list whose worst gain is at most half the unbraced.
    gains = got["gains"]
    assert gains[0] > 0 and min(gains) < gains[0]
    assert b > 0 and gains[[0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5].index(b)] <= gains[0] / 2
