#!/usr/bin/env python3
"""Speed of the Python package against the C++ it calls (medians of N runs):

1. inverse_dynamics on 10^6 states from Python against the same loop in C++
   (BM_InverseDynamicsArrays of build/dynamics_bench: flat arrays in, six component arrays out);
2. the default study (configs/thesis-chapter3.toml) through run_study against the command line,
   both as whole processes (`python3 -c "import wristlab; wristlab.run_study(...)"` and
   `wristlab run --no-plots`) and the run_study call alone.

Usage: bench/python_bench.py [BUILD_DIR] [N]   (run with the interpreter the package is built for)
"""
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

root = pathlib.Path(__file__).resolve().parent.parent
build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else root / "build").resolve()
n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
sys.path.insert(0, str(build / "python"))
import numpy as np  # noqa: E402

import wristlab  # noqa: E402


def median_of(f):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


# 1. inverse dynamics of 10^6 states.
rng = np.random.default_rng(42)
q, qd, qdd = rng.uniform(-1, 1, (10**6, 3)), rng.uniform(-3, 3, (10**6, 3)), rng.uniform(-30, 30, (10**6, 3))
p = wristlab.Parameters.preset("mean")
py_s = median_of(lambda: wristlab.inverse_dynamics(p, q, qd, qdd))
out = subprocess.run([str(build / "dynamics_bench"), "--benchmark_filter=BM_InverseDynamicsArrays",
                      f"--benchmark_repetitions={n}", "--benchmark_format=json"],
                     capture_output=True, text=True, check=True).stdout
runs = json.loads(out)["benchmarks"]
cpp_s = next(b["real_time"] for b in runs if b.get("aggregate_name") == "median") / 1e3  # ms -> s
print(f"inverse_dynamics, 10^6 states: Python {py_s * 1e3:.1f} ms, C++ loop {cpp_s * 1e3:.1f} ms, "
      f"ratio {py_s / cpp_s:.2f} (medians of {n})")

# 2. the default study.
config = str(root / "configs" / "thesis-chapter3.toml")
with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ, PYTHONPATH=str(build / "python"))
    cli = median_of(lambda: subprocess.run([str(build / "wristlab"), "run", config, "--no-plots", "--out", tmp + "/cli"],
                                           check=True, capture_output=True))
    script = f"import wristlab; wristlab.run_study({config!r}, out={tmp + '/py'!r})"
    py_process = median_of(lambda: subprocess.run([sys.executable, "-c", script], check=True, env=env))
    py_import = median_of(lambda: subprocess.run([sys.executable, "-c", "import wristlab"], check=True, env=env))
    py_call = median_of(lambda: wristlab.run_study(config, out=tmp + "/call"))
print(f"default study: command line {cli:.3f} s; Python process {py_process:.3f} s (of which "
      f"interpreter start and import {py_import:.3f} s); run_study call {py_call:.3f} s; "
      f"call / command line {py_call / cli:.2f} (medians of {n})")
