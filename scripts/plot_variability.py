#!/bin/sh
# Plots of the uncontrolled-manifold analysis from the CSV files that `wristlab run` (with
# [trials]) and `wristlab analyze-variability` write: V_UCM and V_ORT (pooled over targets)
# against normalised time, and dV at the movement's end against target angle, per hypothesis.
# Usage: scripts/plot_variability.py RESULTS_DIR
# Runs with the first Python that imports matplotlib (Debian's is /usr/bin/python3).
''':'
for py in /usr/bin/python3 python3 python; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c "import matplotlib" >/dev/null 2>&1; then
    exec "$py" "$0" "$@"
  fi
done
echo "plot_variability: no Python with matplotlib found; no plots drawn" >&2
exit 1
'''
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def number(s):
    return float("nan") if s in ("", "nan") else float(s)


def main(d):
    series = [r for r in rows(os.path.join(d, "variability.csv")) if r["point"] == "0"]
    end = [r for r in rows(os.path.join(d, "variability-end.csv")) if r["point"] == "0"]
    names = list(dict.fromkeys(r["hypothesis"] for r in end))
    if not names:
        print("plot_variability: no trials in " + d, file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name in names:
        pooled = [r for r in series if r["hypothesis"] == name and r["target_angle_deg"] == "pooled"]
        t = [number(r["time"]) for r in pooled]
        line, = ax.semilogy(t, [number(r["v_ucm"]) for r in pooled], label=name + " V_UCM")
        ax.semilogy(t, [number(r["v_ort"]) for r in pooled], "--", color=line.get_color(), label=name + " V_ORT")
    ax.set_xlabel("normalised time")
    ax.set_ylabel("variance per DOF [rad^2] (pooled over targets)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "variability_time.png"), dpi=120)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name in names:
        per = [r for r in end if r["hypothesis"] == name and r["target_angle_deg"] != "pooled"]
        ax.plot([number(r["target_angle_deg"]) for r in per], [number(r["dv"]) for r in per], ".-", label=name)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_ylim(-1.6, 3.1)
    ax.set_xlabel("target angle [deg]")
    ax.set_ylabel("dV at the end")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "variability_end.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
