"""Shared fixtures of the Python package's tests: the command line (the reference the package
is compared with), the project's root, and CSV tables read as NumPy columns."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    return os.environ.get("WRISTLAB_CLI", str(ROOT / "build" / "wristlab"))


def run_cli(*args, check=True, cwd=ROOT):
    """Runs the command line; returns (exit code, stdout, stderr)."""
    r = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check and r.returncode != 0:
        raise AssertionError(f"wristlab {' '.join(map(str, args))} failed: {r.stderr}")
    return r.returncode, r.stdout, r.stderr


def cli_error(*args, cwd=ROOT):
    """The one-line error the command line prints for bad input, without its "wristlab: " prefix."""
    code, _, err = run_cli(*args, check=False, cwd=cwd)
    assert code == 2, err
    line = err.strip()
    assert line.startswith("wristlab: ") and "\n" not in line, err
    return line[len("wristlab: "):]


def read_columns(path_or_text):
    """A CSV table as {column: float array} (strings where a column is not numeric)."""
    text = pathlib.Path(path_or_text).read_text() if isinstance(path_or_text, pathlib.Path) else path_or_text
    rows = [r for r in csv.reader(text.splitlines()) if r and not r[0].startswith("#")]
    columns = {}
    for k, name in enumerate(rows[0]):
        cells = [r[k] for r in rows[1:]]
        try:
            columns[name] = np.array([float(c) for c in cells])
        except ValueError:
            columns[name] = np.array(cells, dtype=object)
    return columns


@pytest.fixture(scope="session")
def default_study_cli(tmp_path_factory):
    """The default study (configs/thesis-chapter3.toml) as the command line writes it."""
    out = tmp_path_factory.mktemp("cli-default-study")
    run_cli("run", "configs/thesis-chapter3.toml", "--no-plots", "--out", out)
    return out
