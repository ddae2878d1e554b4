#!/usr/bin/env python3
"""Writes python/wristlab/_wristlab.pyi, the type stubs of the extension module, from the
module itself: mypy's stubgen reads the signatures pybind11 puts in the docstrings, and the
NumPy types pybind11 spells its own way (numpy.ndarray[numpy.float64[3, 1]]) become
numpy.typing.NDArray[numpy.float64]. tests/python/test_stubs.py checks that the stubs are what
this script writes and that they name everything the module has.

Usage: PYTHONPATH=build/python scripts/update_stubs.py [--check]
"""
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
STUB = ROOT / "python" / "wristlab" / "_wristlab.pyi"


def static_methods():
    """{class name: [its static methods]} of the module, which stubgen writes as instance methods."""
    import inspect

    from wristlab import _wristlab
    return {name: [m for m, v in cls.__dict__.items() if isinstance(v, staticmethod)]
            for name, cls in inspect.getmembers(_wristlab, inspect.isclass)}


def fix(text):
    for cls, methods in static_methods().items():
        head = text.find(f"class {cls}")
        if head < 0:
            continue
        end = text.find("\nclass ", head + 1)
        end = len(text) if end < 0 else end
        body = text[head:end]
        for m in methods:
            body = re.sub(rf"\n    def {m}\(self(, )?", lambda g: f"\n    @staticmethod\n    def {m}(", body)
        text = text[:head] + body + text[end:]
    # numpy.ndarray[numpy.float64[3, 1]], numpy.ndarray[numpy.float64[m, 3]], ... -> NDArray.
    text = re.sub(r"numpy\.ndarray\[numpy\.(\w+)(\[[^\]]*\])?(, flags\.\w+)*\]", r"numpy.typing.NDArray[numpy.\1]", text)
    text = re.sub(r"numpy\.ndarray\[([^\[\]]*)\]", r"numpy.typing.NDArray[numpy.float64]", text)
    # pybind11's names of its own argument kinds: a py::function is a callable, a py::handle
    # anything (a path or a dict, an array or a number: the bindings check and raise ValueError).
    text = re.sub(r": function\b", ": typing.Callable[..., typing.Any]", text)
    text = re.sub(r"\bhandle\b", "typing.Any", text)
    # A class with __eq__ and no hash, and __eq__ as object's signature says (mypy's rules).
    text = text.replace("__hash__: ClassVar[None] = ...", "__hash__: ClassVar[None] = ...  # type: ignore[assignment]")
    text = re.sub(r"def __eq__\(self, arg0: \w+\)", "def __eq__(self, arg0: object)", text)
    # stubgen leaves out module attributes with dunder names.
    text = text.rstrip("\n") + "\n\n__version__: str\n"
    if "numpy.typing" in text and "import numpy.typing" not in text:
        text = re.sub(r"^(import numpy\n)", r"\1import numpy.typing\n", text, count=1, flags=re.M)
        if "import numpy.typing" not in text:
            text = "import numpy\nimport numpy.typing\n" + text
    if "typing." in text and not re.search(r"^import typing$", text, flags=re.M):
        text = "import typing\n" + text
    header = ('"""Type stubs of wristlab._wristlab, written by scripts/update_stubs.py from the module: do not edit."""\n')
    return header + text


def generate():
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run([sys.executable, "-c", "from mypy.stubgen import main; main()",
                            "-m", "wristlab._wristlab", "-o", out],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"stubgen failed:\n{r.stdout}{r.stderr}")
        return fix((pathlib.Path(out) / "wristlab" / "_wristlab.pyi").read_text())


def main():
    text = generate()
    if "--check" in sys.argv[1:]:
        if not STUB.exists() or STUB.read_text() != text:
            print(f"{STUB.relative_to(ROOT)} is stale: run PYTHONPATH=build/python scripts/update_stubs.py",
                  file=sys.stderr)
            return 1
        return 0
    STUB.write_text(text)
    print(f"wrote {STUB.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
