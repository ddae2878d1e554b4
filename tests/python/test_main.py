"""`python3 -m wristlab ...` is the command line: the same version line as the package's
__version__, the same output and exit codes (from the build folder here; tests/packaging/ checks
the installed package)."""

import subprocess
import sys

import wristlab
from conftest import ROOT, run_cli


def module(*args):
    return subprocess.run([sys.executable, "-m", "wristlab", *map(str, args)], capture_output=True, text=True, cwd=ROOT)


def test_version_is_the_packages():
    r = module("--version")
    assert r.returncode == 0 and r.stdout.splitlines()[0] == f"wristlab {wristlab.__version__}"
    assert r.stdout == run_cli("--version")[1]


def test_commands_and_errors_are_the_command_lines(tmp_path):
    r = module("modes", "--params", "mean", "--output", tmp_path / "modes.csv")
    assert r.returncode == 0, r.stderr
    run_cli("modes", "--params", "mean", "--output", tmp_path / "cli.csv")
    assert (tmp_path / "modes.csv").read_text() == (tmp_path / "cli.csv").read_text()
    bad = module("modes", "--params", "nonsense")
    assert bad.returncode == 2 and bad.stderr.startswith("wristlab: ")
