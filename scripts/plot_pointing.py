#!/bin/sh
# Plots of a pointing study like Figures 3-4, 3-5 and 3-6 of the thesis, from the CSV files that
# `wristlab analyze-pointing` writes. Usage: scripts/plot_pointing.py RESULTS_DIR
# Runs with the first Python that imports matplotlib (Debian's is /usr/bin/python3).
''':'
for py in /usr/bin/python3 python3 python; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c "import matplotlib" >/dev/null 2>&1; then
    exec "$py" "$0" "$@"
  fi
done
echo "plot_pointing: no Python with matplotlib found; no plots drawn" >&2
exit 1
'''
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(d):
    movements = rows(os.path.join(d, "movements.csv"))
    fits = [r for r in rows(os.path.join(d, "subject_fits.csv")) if r["subject"] not in ("mean", "sd")]
    mean = [r for r in rows(os.path.join(d, "mean_curve.csv")) if r["correction"] == "drift"]
    subjects = sorted({m["subject"] for m in movements})
    by_subject = {f["subject"]: f for f in fits}
    theta = [i * 1.0 for i in range(361)]

    # Figure 3-4: Delta-PS of each subject against the drift-corrected target angle.
    n = len(subjects)
    cols = min(5, n)
    rows_n = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(3.2 * cols, 2.6 * rows_n), squeeze=False, sharey=True)
    for k, s in enumerate(subjects):
        ax = axes[k // cols][k % cols]
        ms = [m for m in movements if m["subject"] == s]
        kept = [m for m in ms if m["kept"] == "kept"]
        out = [m for m in ms if m["kept"] != "kept"]
        ax.plot([float(m["target_angle_deg"]) for m in kept], [float(m["delta_ps_deg"]) for m in kept], ".", ms=2)
        ax.plot([float(m["target_angle_deg"]) for m in out], [float(m["delta_ps_deg"]) for m in out], "x", ms=3,
                color="gray")
        ax.set_title(s, fontsize=9)
        ax.set_xlim(0, 360)
        ax.set_xticks([0, 90, 180, 270, 360])
    for k in range(n, rows_n * cols):
        axes[k // cols][k % cols].axis("off")
    fig.supxlabel("target angle (deg, drift-corrected; 0 radial, 90 extension)")
    fig.supylabel("Delta-PS (deg, + pronation)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig3-4-delta-ps-per-subject.png"), dpi=120)

    # Figure 3-5: the across-subject mean curve and its sine fit.
    import json
    summary = json.load(open(os.path.join(d, "summary.json")))
    f = summary["mean_curve"]["fit"]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([float(r["angle_deg"]) for r in mean], [float(r["mean_delta_ps_deg"]) for r in mean], "o", label="mean")
    if f["status"] == "ok":
        ax.plot(theta, [f["amplitude_deg"] * math.sin(f["frequency_cycles_per_rev"] * math.radians(t) +
                                                     math.radians(f["phase_deg"])) for t in theta],
                label="A=%.2f, B=%.2f, C=%.0f" % (f["amplitude_deg"], f["frequency_cycles_per_rev"], f["phase_deg"]))
    ax.set_xlabel("target angle (deg)")
    ax.set_ylabel("mean Delta-PS (deg)")
    ax.set_xlim(0, 360)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig3-5-mean-delta-ps.png"), dpi=120)

    # Figure 3-6: the subjects' sine fits.
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for s in subjects:
        if s not in by_subject:
            continue
        r = by_subject[s]
        a, b, c = float(r["amplitude_deg"]), float(r["frequency_cycles_per_rev"]), float(r["phase_deg"])
        ax.plot(theta, [a * math.sin(b * math.radians(t) + math.radians(c)) for t in theta], label=s, lw=1)
    ax.set_xlabel("target angle (deg)")
    ax.set_ylabel("fitted Delta-PS (deg)")
    ax.set_xlim(0, 360)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig3-6-subject-fits.png"), dpi=120)
    print("plots written to", d)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_pointing.py RESULTS_DIR")
    main(sys.argv[1])
