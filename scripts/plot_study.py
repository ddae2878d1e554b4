#!/usr/bin/env python3
"""Plots of a wristlab study, drawn from its summary.json (the numbers never depend on them);
the curves of a compact summary come from predictions.csv beside it.

Usage: plot_study.py SUMMARY_JSON OUTPUT_DIR

Writes, as PNG and SVG:
  delta_ps             Delta-PS of every hypothesis against target angle, one panel per sweep
                       point (like Figure 3-7 of the thesis)
  interaction_subjects the interaction hypotheses over the subjects' sine fits (like Figure 3-9)
  amplitude_sweep      peak |Delta-PS| and sine amplitude against the swept parameter (sweeps only)
  tornado_<hypothesis> elasticities of each fit quantity to each parameter, ranked by |elasticity|
                       of the first quantity ([sensitivity] only; the perturbed points are not
                       drawn in the plots above, which show the base)
  estimate_profile     the misfit along each fitted parameter around the optimum ([estimate] only)
  trajectories         screen-plane paths and the PS time course of a few targets, free paths
                       solid, minimum-jerk paths dashed ([output] trajectories; from
                       trajectories.csv beside the summary; first sweep point)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

INTERACTION = ("interaction", "coupled_interaction")


def save(fig, out_dir, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, f"{name}.{ext}"), dpi=150 if ext == "png" else None,
                    bbox_inches="tight")
    plt.close(fig)


# A compact summary (docs/study.md) has no targets: the curves come from predictions.csv beside it.
_predictions = {}


def read_predictions(summary_path):
    path = os.path.join(os.path.dirname(summary_path), "predictions.csv")
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["status"] == "failed" or row["delta_ps_deg"] == "nan":
                continue
            key = (int(row["sweep_point"]), row["hypothesis"])
            _predictions.setdefault(key, []).append((float(row["target_angle_deg"]), float(row["delta_ps_deg"])))


def curve(h, point):
    if "targets" in h:
        pts = [(t["angle_deg"], t["delta_ps_deg"]) for t in h["targets"]
               if t["status"] != "failed" and t["delta_ps_deg"] is not None]
    else:
        pts = _predictions.get((point, h["name"]), [])
    return [p[0] for p in pts], [p[1] for p in pts]


def style_angle_axis(ax):
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.grid(True, lw=0.3, alpha=0.5)


def shown_points(s):
    # A sensitivity study's perturbed points differ from the base by a percent: draw the base.
    return s["sweep"][:1] if "sensitivity" in s else s["sweep"]


def plot_delta_ps(s, out_dir):
    points = shown_points(s)
    n = len(points)
    cols = 1 if n == 1 else 2
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(8 * cols if n > 1 else 9, 4.2 * rows), squeeze=False,
                             sharex=True)
    for k, p in enumerate(points):
        ax = axes[k // cols][k % cols]
        for h in p["hypotheses"]:
            x, y = curve(h, k)
            ax.plot(x, y, marker=".", ms=3, lw=1.2, label=h["name"])
        style_angle_axis(ax)
        ax.set_title(p["label"] if n > 1 else f"{s['study']}: predicted change in PS")
        ax.set_ylabel("Delta-PS [deg] (+ pronation)")
        ax.legend(fontsize=7, ncol=2)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("target angle [deg] (0 radial deviation, 90 extension, 180 ulnar, 270 flexion)")
    save(fig, out_dir, "delta_ps")


def plot_interaction_subjects(s, out_dir):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    th = [k * 0.5 for k in range(721)]
    for j, sub in enumerate(s["experiment"]["subjects"]):
        a, b, c = sub["amplitude_deg"], sub["frequency_cycles_per_rev"], sub["phase_deg"]
        y = [a * math.sin(b * math.radians(t) + math.radians(c)) for t in th]
        ax.plot(th, y, color="0.55", lw=0.7, label="subjects' sine fits (Table 3-1)" if j == 0 else None)
    drawn = 0
    for k, p in enumerate(shown_points(s)):
        for h in p["hypotheses"]:
            if h["name"] not in INTERACTION:
                continue
            x, y = curve(h, k)
            label = h["name"] + ("" if len(shown_points(s)) == 1 else f" ({p['label']})")
            ax.plot(x, y, lw=2.2, label=label)
            drawn += 1
    style_angle_axis(ax)
    ax.set_xlabel("target angle [deg]")
    ax.set_ylabel("Delta-PS [deg]")
    ax.set_title("Interaction hypotheses and the subjects' sine fits" if drawn else
                 "Subjects' sine fits (no interaction hypothesis in this study)")
    ax.legend(fontsize=7)
    save(fig, out_dir, "interaction_subjects")


def plot_amplitude_sweep(s, out_dir):
    points = shown_points(s)
    if len(points) < 2:
        return
    keys = s.get("sweep_keys", [])
    numeric = len(keys) == 1 and all(isinstance(p["point"].get(keys[0]), (int, float)) for p in points)
    x = [p["point"][keys[0]] for p in points] if numeric else list(range(len(points)))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, h in enumerate(points[0]["hypotheses"]):
        peak = [p["hypotheses"][i]["peak_abs_delta_ps_deg"] for p in points]
        amp = [p["hypotheses"][i]["fit"]["amplitude_deg"] for p in points]
        line, = ax.plot(x, peak, marker="o", label=f"{h['name']} peak |Delta-PS|")
        ax.plot(x, amp, marker="x", ls="--", color=line.get_color(), label=f"{h['name']} sine amplitude")
    e = s["experiment"]["amplitude_deg"]
    ax.axhline(e["mean"], color="k", lw=1, label="experiment, mean subject amplitude")
    ax.axhspan(e["mean"] - e["sd"], e["mean"] + e["sd"], color="0.85", label="+- 1 SD")
    if numeric:
        ax.set_xlabel(keys[0])
    else:
        ax.set_xticks(x)
        ax.set_xticklabels([p["label"] for p in points], rotation=20, fontsize=7)
    ax.set_ylabel("amplitude [deg]")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    save(fig, out_dir, "amplitude_sweep")


def plot_tornado(s, out_dir):
    sens = s.get("sensitivity")
    if not sens:
        return
    quantities = sens["quantities"]
    units = sens.get("units", {})
    for h in s["hypotheses"]:
        name = h["name"]
        e = {(r["parameter"], r["quantity"]): r["elasticity"] for r in sens["elasticities"]
             if r["hypothesis"] == name}
        order = [r["parameter"] for r in sens["ranking"][name][quantities[0]]]
        n = len(order)
        fig, axes = plt.subplots(1, len(quantities), figsize=(3.2 * len(quantities) + 1, 0.28 * n + 1.6),
                                 sharey=True, squeeze=False)
        for k, q in enumerate(quantities):
            ax = axes[0][k]
            vals = [e.get((p, q)) for p in order]
            vals = [v if v is not None else 0.0 for v in vals]
            y = list(range(n))[::-1]  # the largest at the top
            ax.barh(y, vals, color=["tab:red" if v < 0 else "tab:blue" for v in vals])
            ax.axvline(0.0, color="k", lw=0.6)
            ax.set_yticks(y)
            ax.set_yticklabels(order, fontsize=7)
            ax.set_title(f"{q}" + (f" [{units[q]}]" if q in units else ""), fontsize=9)
            ax.grid(True, axis="x", lw=0.3, alpha=0.5)
            ax.set_xlabel("elasticity (% per %)", fontsize=8)
        fig.suptitle(f"{name}: local sensitivity at the base parameters, h = {sens['relative_step']:g} "
                     f"(ranked by |{quantities[0]}|)", fontsize=10)
        fig.tight_layout()
        save(fig, out_dir, f"tornado_{name}")


def plot_estimate_profile(s, out_dir):
    est = s.get("estimate")
    if not est or not est["results"]:
        return
    keys = [p["key"] for p in est["parameters"]]
    fig, axes = plt.subplots(1, len(keys), figsize=(5.5 * len(keys), 4.2), squeeze=False)
    many = len(est["results"]) > 1
    for k, key in enumerate(keys):
        ax = axes[0][k]
        for r in est["results"]:
            prof = next(p for p in r["profiles"] if p["key"] == key)
            pts = [(v, m) for v, m in zip(prof["values"], prof["misfit"]) if m is not None]
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1.0 if many else 1.8,
                            label=r["target"]["label"])
            ax.plot([r["best"][key]], [r["misfit"]], "o", color=line.get_color(), ms=4)
        ax.set_xlabel(key)
        ax.set_ylabel("misfit")
        ax.set_yscale("symlog", linthresh=1e-2)
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(fontsize=6 if many else 8, ncol=2 if many else 1)
    fig.suptitle(f"{est['hypothesis']} against {est['against']}: misfit profile "
                 f"({', '.join(est['quantities'])}; the others at their best)", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "estimate_profile")


TRAJECTORY_TARGETS_DEG = (0.0, 90.0, 180.0, 270.0)


def read_trajectories(path):
    """{(hypothesis, path kind): {target angle: [rows]}} of sweep point 0."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["sweep_point"] != "0":
                continue
            key = (row["hypothesis"], row["path"])
            out.setdefault(key, {}).setdefault(float(row["target_angle_deg"]), []).append(row)
    return out


def plot_trajectories(s, summary_path, out_dir):
    path = os.path.join(os.path.dirname(os.path.abspath(summary_path)), "trajectories.csv")
    if not os.path.exists(path):
        return
    movements = read_trajectories(path)
    if not movements:
        return
    angles = sorted({a for per_target in movements.values() for a in per_target})
    # The targets nearest 0, 90, 180 and 270 deg (the study's own, whatever its count).
    shown = sorted({min(angles, key=lambda a: abs((a - w + 180.0) % 360.0 - 180.0))
                    for w in TRAJECTORY_TARGETS_DEG})
    # One colour per registered hypothesis, so that a free path and its minimum-jerk
    # counterpart (a variant, `hypothesis = ...`) share it: solid free, dashed minimum jerk.
    base = {h["name"]: (h.get("options") or {}).get("hypothesis", h["name"]) for h in s.get("hypotheses", [])}
    families = sorted({base.get(h, h) for h, _ in movements})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(2, len(shown), figsize=(4.2 * len(shown), 8), squeeze=False)
    for k, angle in enumerate(shown):
        ax_screen, ax_ps = axes[0][k], axes[1][k]
        for (hyp, kind), per_target in sorted(movements.items()):
            rows = per_target.get(angle)
            if not rows:
                continue
            colour = colours[families.index(base.get(hyp, hyp)) % len(colours)]
            style = "-" if kind == "free" else "--"
            label = f"{hyp} ({kind.replace('_', ' ')})" if k == 0 else None
            ax_screen.plot([float(r["screen_x"]) for r in rows], [float(r["screen_y"]) for r in rows],
                           style, color=colour, label=label)
            ax_ps.plot([float(r["time_s"]) for r in rows], [float(r["alpha_deg"]) for r in rows],
                       style, color=colour)
        ax_screen.plot([0.0], [0.0], "k+")
        ax_screen.set_aspect("equal", adjustable="datalim")
        ax_screen.set_title(f"target {angle:g} deg: screen path")
        ax_screen.set_xlabel("screen x (C = 1)")
        ax_ps.set_title(f"target {angle:g} deg: PS angle")
        ax_ps.set_xlabel("time [s]")
    axes[0][0].set_ylabel("screen y")
    axes[1][0].set_ylabel("alpha [deg]")
    fig.legend(loc="lower center", ncol=4, fontsize="small")
    fig.suptitle("Predicted movements: free paths solid, minimum-jerk paths dashed "
                 "(a hypothesis and its variants share a colour)")
    fig.tight_layout(rect=(0, 0.08, 1, 0.96))
    save(fig, out_dir, "trajectories")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        s = json.load(f)
    if s.get("summary") == "compact":
        read_predictions(sys.argv[1])
    out_dir = sys.argv[2]
    plot_delta_ps(s, out_dir)
    plot_interaction_subjects(s, out_dir)
    plot_amplitude_sweep(s, out_dir)
    plot_tornado(s, out_dir)
    plot_estimate_profile(s, out_dir)
    plot_trajectories(s, sys.argv[1], out_dir)
    print(f"plots: written to {out_dir}", file=sys.stderr)


if __name__ == "__main__":
    main()
