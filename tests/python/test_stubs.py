"""The type stubs of the extension (python/wristlab/_wristlab.pyi) are what
scripts/update_stubs.py writes from the built module, and name every public function and
class of the module with its methods, as `inspect` sees them; mypy accepts them."""

import ast
import inspect
import shutil
import subprocess
import sys

import pytest

import wristlab
from wristlab import _wristlab
from conftest import ROOT

STUB = ROOT / "python" / "wristlab" / "_wristlab.pyi"


def test_stubs_are_current():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "update_stubs.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_stubs_name_everything_the_module_has():
    tree = ast.parse(STUB.read_text())
    top = {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    for name, obj in inspect.getmembers(_wristlab):
        if name.startswith("__"):
            continue
        if inspect.isclass(obj) or inspect.isroutine(obj):
            assert name in top, name
        if inspect.isclass(obj):
            methods = {n.name for n in top[name].body if isinstance(n, ast.FunctionDef)}
            for member, _ in inspect.getmembers(obj, inspect.isroutine):
                if not member.startswith("_") and member in obj.__dict__:
                    assert member in methods, f"{name}.{member}"


def test_mypy_accepts_the_stubs():
    mypy = shutil.which("mypy") or "/usr/bin/mypy"
    if not shutil.which(mypy):
        pytest.skip("mypy is not installed (scripts/install-deps)")
    r = subprocess.run([mypy, "--no-incremental", str(STUB)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
