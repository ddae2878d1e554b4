#!/bin/sh
# Plots like Figures 2-2..2-5 of Peaden 2013 from results/<study>/movements.csv and summary.json.
# Usage: scripts/plot_torques.py RESULTS_DIR
# Runs with the first Python that imports matplotlib (Debian's is /usr/bin/python3).
''':'
for py in /usr/bin/python3 python3 python; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c "import matplotlib" >/dev/null 2>&1; then
    exec "$py" "$0" "$@"
  fi
done
echo "plot_torques: no Python with matplotlib found; no plots drawn" >&2
exit 1
'''
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ELEMENTS = ["inertia", "damping", "stiffness", "gravity"]
COLORS = {"inertia": "tab:blue", "damping": "tab:red", "stiffness": "tab:green", "gravity": "tab:gray"}


def main(d):
    with open(os.path.join(d, "movements.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    dur = [float(r["duration_s"]) for r in rows]

    # Figure 2-2: element torques against movement duration, all and PS-only targets.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, subset, title in ((axes[0], rows, "all targets"),
                              (axes[1], [r for r in rows if r["category"] == "PS"], "pure PS targets")):
        for e in ELEMENTS:
            ax.plot([float(r["duration_s"]) for r in subset], [float(r["M_" + e]) for r in subset], ".",
                    ms=2, color=COLORS[e], label=e, alpha=0.5)
        ax.set_xlabel("movement duration [s]")
        ax.set_title(title)
    axes[0].set_ylabel("mean torque magnitude (Eq. 2-3) [N m]")
    axes[0].legend(markerscale=5)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig2-2-elements.png"), dpi=120)

    # Figure 2-3: mean element torque by target category, error bars 1 SE.
    cats = [c for c in ["all", "PS", "FE", "RUD", "PS-FE-RUD"] if c in summary["categories"]]
    fig, ax = plt.subplots(figsize=(8, 4))
    w = 0.2
    for k, e in enumerate(ELEMENTS):
        m = [summary["categories"][c]["elements"][e]["mean"] for c in cats]
        se = [summary["categories"][c]["elements"][e]["se"] for c in cats]
        ax.bar([i + (k - 1.5) * w for i in range(len(cats))], m, w, yerr=se, color=COLORS[e], label=e)
    ax.set_xticks(range(len(cats)), cats)
    ax.set_ylabel("mean torque magnitude [N m]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig2-3-categories.png"), dpi=120)

    # Figure 2-4: interaction-to-main ratios per movement and their means (95 % CI).
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for e in ["inertia", "damping", "stiffness"]:
        axes[0].plot(dur, [100 * float(r["R_" + e]) for r in rows], ".", ms=2, color=COLORS[e], label=e, alpha=0.5)
    axes[0].set_xlabel("movement duration [s]")
    axes[0].set_ylabel("interaction / main torque [%]")
    axes[0].legend(markerscale=5)
    names = ["inertia", "damping", "stiffness", "all"]
    allstats = summary["categories"]["all"]["ratios"]
    means = [100 * allstats[n]["mean"] for n in names]
    err = [100 * (allstats[n]["ci95_high"] - allstats[n]["mean"]) for n in names]
    axes[1].bar(names, means, yerr=err, color=[COLORS.get(n, "black") for n in names])
    axes[1].set_ylabel("mean ratio [%] (95 % CI)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig2-4-ratios.png"), dpi=120)

    # Figure 2-5: box plots of each movement's mean and max error per approximation.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    keys = ["no_velocity", "linearized", "decoupled"]
    for ax, kind in ((axes[0], "mean"), (axes[1], "max")):
        ax.boxplot([[float(r["E_%s_%s_pct" % (k, kind)]) for r in rows] for k in keys], showfliers=False)
        ax.set_xticks([1, 2, 3], ["1: no-velocity", "2: linearized", "3: decoupled"])
        ax.set_ylabel("%s error [%% of peak torque]" % kind)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig2-5-approximations.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_torques.py RESULTS_DIR")
    main(sys.argv[1])
