"""The Python package installed as a user would, offline: `pip install --no-build-isolation
--no-index .` into a virtual environment made with --system-site-packages and into the user's
site (PYTHONUSERBASE, so the test's home stays clean), and a wheel from `python3 -m build
--no-isolation --wheel` installed into a second environment. Each is then used from an empty
folder with no PYTHONPATH: `import wristlab` finds its configs, data and plot scripts,
`__version__` is what `python -m wristlab --version` prints, and a study runs. mypy (Debian's)
checks a user's script against the installed package's stubs. The build reuses this build
folder's extension and program (WRISTLAB_BUILD_DIR); each step's time goes to
<build>/packaging-times.txt."""

import os
import pathlib
import shutil
import subprocess
import sys
import time
import venv

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("WRISTLAB_BUILD_DIR", ROOT / "build"))
PYTHON = "/usr/bin/python3"

USE = r'''
import os, sys, wristlab
share = wristlab.share_dir()
assert os.path.realpath(share).startswith(os.path.realpath(os.path.dirname(wristlab.__file__))), share
for part in ("configs/thesis-chapter3.toml", "data/table-3-1-experimental-fits.csv", "scripts/plot_study.py"):
    assert os.path.exists(os.path.join(share, part)), part
study = wristlab.run_study(os.path.join(share, "configs", "thesis-chapter3.toml"), out="study")
fits = study.to_pandas("fits")
print(fits[["hypothesis", "amplitude_deg", "phase_deg"]])
assert len(fits) == 7 and os.path.exists("study/report.html")
print("SHARE", share)
print("VERSION", wristlab.__version__)
'''


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "WRISTLAB_DATA_DIR", "PYTHONUSERBASE")}
    env.update(extra)
    return env


def run(args, **kw):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, args))}:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout


def timed(label, args, **kw):
    start = time.monotonic()
    out = run(args, **kw)
    seconds = time.monotonic() - start
    with open(BUILD / "packaging-times.txt", "a") as f:
        f.write(f"{label}: {seconds:.1f} s\n")
    return out


@pytest.fixture(scope="module", autouse=True)
def needs_tools():
    for module in ("pip", "setuptools", "wheel", "build"):
        if subprocess.run([PYTHON, "-c", f"import {module}"], capture_output=True).returncode != 0:
            pytest.skip(f"python3-{module} is not installed (scripts/install-deps)")
    if not (BUILD / "CMakeCache.txt").exists():
        pytest.skip(f"{BUILD} is not a configured build folder")
    (BUILD / "packaging-times.txt").unlink(missing_ok=True)


def check_installed(python, folder, env):
    """Uses the installed package from an empty folder; returns its version."""
    folder.mkdir()
    out = run([python, "-c", USE], cwd=folder, env=env)
    version = out.split("VERSION ")[1].strip()
    share = out.split("SHARE ")[1].split("\n")[0]
    cli = run([python, "-m", "wristlab", "--version"], cwd=folder, env=env)
    assert cli.splitlines()[0] == f"wristlab {version}", cli
    # The command line's commands run through the package's program.
    run([python, "-m", "wristlab", "run", f"{share}/configs/thesis-chapter3.toml", "--out", "cli", "--no-plots"],
        cwd=folder, env=env)
    assert (folder / "cli" / "report.html").exists()
    return version


def make_venv(path):
    venv.EnvBuilder(system_site_packages=True, with_pip=False, symlinks=True).create(path)
    # Debian's pip, run by the environment's interpreter, installs into the environment.
    return path / "bin" / "python"


def test_pip_install_into_a_virtual_environment_and_mypy(tmp_path):
    python = make_venv(tmp_path / "venv")
    env = clean_env(WRISTLAB_BUILD_DIR=str(BUILD))
    timed("pip install into a venv", [python, "-m", "pip", "install", "--no-build-isolation", "--no-index",
                                      "--no-deps", "-q", ROOT], env=env, cwd=tmp_path)
    version = check_installed(python, tmp_path / "elsewhere", clean_env())
    assert version == run([BUILD / "wristlab", "--version"]).splitlines()[0].split()[1]
    # A user's script, checked by mypy against the installed stubs: a correct one passes, a
    # wrong argument type is reported.
    good = tmp_path / "good.py"
    good.write_text("import wristlab\np = wristlab.Parameters.preset('mean')\nm = wristlab.modes(p)\n"
                    "s = wristlab.run_study('x.toml')\nprint(s.summary, m)\n")
    bad = tmp_path / "bad.py"
    bad.write_text("import wristlab\nwristlab.targets(count='72')\n")
    mypy = shutil.which("mypy") or "/usr/bin/mypy"
    args = [mypy, "--python-executable", python, "--no-incremental", "--cache-dir", tmp_path / "mypy-cache"]
    r = subprocess.run([*map(str, args), str(good)], capture_output=True, text=True, cwd=tmp_path, env=clean_env())
    assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run([*map(str, args), str(bad)], capture_output=True, text=True, cwd=tmp_path, env=clean_env())
    assert r.returncode == 1 and '"targets"' in r.stdout, r.stdout + r.stderr


def test_wheel_builds_and_installs_into_a_second_environment(tmp_path):
    env = clean_env(WRISTLAB_BUILD_DIR=str(BUILD))
    timed("wheel build (python3 -m build --no-isolation --wheel)",
          [PYTHON, "-m", "build", "--no-isolation", "--wheel", "--outdir", tmp_path / "dist", ROOT], env=env, cwd=ROOT)
    wheels = list((tmp_path / "dist").glob("wristlab-*.whl"))
    assert len(wheels) == 1 and "-cp3" in wheels[0].name and "linux" in wheels[0].name, wheels
    python = make_venv(tmp_path / "venv2")
    timed("wheel install into a second venv", [python, "-m", "pip", "install", "--no-index", "--no-deps", "-q", wheels[0]],
          env=clean_env(), cwd=tmp_path)
    check_installed(python, tmp_path / "elsewhere", clean_env())


def test_pip_install_into_the_user_site(tmp_path):
    user = tmp_path / "user"
    env = clean_env(WRISTLAB_BUILD_DIR=str(BUILD), PYTHONUSERBASE=str(user))
    # Debian marks its interpreter externally managed (PEP 668): --user needs the override.
    timed("pip install --user", [PYTHON, "-m", "pip", "install", "--user", "--break-system-packages",
                                 "--no-build-isolation", "--no-index", "--no-deps", "-q", ROOT], env=env, cwd=tmp_path)
    check_installed(PYTHON, tmp_path / "elsewhere", clean_env(PYTHONUSERBASE=str(user)))
