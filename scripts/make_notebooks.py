#!/usr/bin/env python3
"""Writes the notebooks of examples/notebooks/ from the cells below, outputs stripped (the tests
execute them: tests/python/test_notebooks.py). Edit here, run `scripts/make_notebooks.py`, and
commit both; the test checks that the notebooks are what this script writes.

Usage: scripts/make_notebooks.py [--check]
"""
import json
import pathlib
import sys

import nbformat

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "examples" / "notebooks"

# Every notebook writes into the folder named by WRISTLAB_NOTEBOOK_OUT (the working directory
# by default) and leaves its numbers in results.json there for the test to compare with the
# command line's.
SETUP = '''import json, os, pathlib
import numpy as np
import wristlab
out = pathlib.Path(os.environ.get("WRISTLAB_NOTEBOOK_OUT", ".")).resolve()
out.mkdir(parents=True, exist_ok=True)
share = pathlib.Path(wristlab.share_dir())
print("wristlab", wristlab.__version__, "- configs and data in", share)'''

NOTEBOOKS = {
    "chapter3-study.ipynb": [
        ("md", """# The Chapter 3 redundancy study, from config to verdicts

Peaden (2013), Chapter 3: seven hypotheses of how the forearm and wrist share a pointing movement
predict the change in pronation-supination (Delta-PS) at 72 targets; each curve's sine fit is
compared with the experiment's (Table 3-1) and gets three verdicts (like Table 3-2). This
notebook runs `configs/thesis-chapter3.toml` (the same as `wristlab run configs/thesis-chapter3.toml`),
shows the fits and verdicts, and draws each hypothesis's curve against the experiment's fit."""),
        ("code", SETUP),
        ("md", "The config as shipped: seven hypotheses, 72 targets 15 deg from neutral."),
        ("code", '''config = share / "configs" / "thesis-chapter3.toml"
print(config.read_text()[:800])'''),
        ("md", "Run it (about 50 ms of predictions) and write the usual outputs, `report.html` included:"),
        ("code", '''study = wristlab.run_study(config, out=out / "thesis-chapter3")
fits = study.to_pandas("fits")
fits[["hypothesis", "amplitude_deg", "frequency_cycles_per_rev", "phase_deg", "peak_abs_delta_ps_deg",
      "verdict_frequency", "verdict_amplitude", "verdict_phase"]]'''),
        ("md", """The experiment's mean fit, Delta-PS = A sin(B theta + C), from the subjects of Table 3-1
(`summary.json`'s `experiment`), and each hypothesis's predictions against it:"""),
        ("code", '''import matplotlib
import matplotlib.pyplot as plt
e = study.summary["experiment"]
A, B, C = e["amplitude_deg"]["mean"], e["frequency_cycles_per_rev"]["mean"], e["phase_deg"]["mean"]
theta = np.linspace(0, 360, 361)
predictions = study.to_pandas()
fig, axes = plt.subplots(2, 4, figsize=(13, 5.5), sharex=True)
for ax, (name, rows) in zip(axes.flat, predictions.groupby("hypothesis", sort=False)):
    ax.plot(rows.target_angle_deg, rows.delta_ps_deg, ".", label=name)
    ax.plot(theta, A * np.sin(np.radians(B * theta) + np.radians(C)), "k--", label="experiment")
    ax.set_title(name, fontsize=9)
axes.flat[-1].axis("off")
fig.supxlabel("target angle theta [deg]"); fig.supylabel("Delta-PS [deg]")
fig.tight_layout()'''),
        ("md", "Which hypotheses match the experiment on all three counts (the thesis: only the interaction ones come close)?"),
        ("code", '''verdicts = fits.set_index("hypothesis")[["verdict_frequency", "verdict_amplitude", "verdict_phase"]]
matching = verdicts.all(axis=1)
print(matching)
(out / "results.json").write_text(json.dumps({
    "study_dir": str(out / "thesis-chapter3"),
    "fits": {h: {"amplitude_deg": float(a), "frequency_cycles_per_rev": float(b), "phase_deg": float(c)}
             for h, a, b, c in zip(fits.hypothesis, fits.amplitude_deg, fits.frequency_cycles_per_rev, fits.phase_deg)},
    "verdicts": {h: [bool(x) for x in v] for h, v in zip(verdicts.index, verdicts.values)},
}))'''),
    ],
    "own-hypothesis.ipynb": [
        ("md", """# A hypothesis of one's own

A hypothesis is a function `predict(params, target)` returning the final posture (alpha, beta,
gamma) [rad]. Registered with `wristlab.register_hypothesis`, it runs in a study beside the
built-in ones, with the same fits and verdicts. Here: the posture that points at the target with
the least elastic energy 1/2 q^T K q (the potential-energy hypothesis without gravity)."""),
        ("code", SETUP),
        ("code", '''def least_elastic_energy(params, target):
    """Scans PS alpha over +-60 deg in 0.5 deg steps; the posture of least 1/2 q^T K q [J]."""
    alphas = np.radians(np.linspace(-60, 60, 241))
    postures = np.array([wristlab.posture_for(target, a) for a in alphas])
    costs = 0.5 * np.einsum("ni,ij,nj->n", postures, params.K, postures)
    best = int(np.argmin(costs))
    return {"posture": postures[best], "cost": float(costs[best])}

wristlab.register_hypothesis("elastic_energy", "least elastic energy 1/2 q^T K q, no gravity",
                             least_elastic_energy, replace=True)
[h for h in wristlab.hypotheses()][:3]'''),
        ("code", '''study = wristlab.run_study({
    "study": "own-hypothesis",
    "hypotheses": {"run": ["elastic_energy", "potential_energy"]},
}, out=out / "own-hypothesis")
fits = study.to_pandas("fits")
fits[["hypothesis", "amplitude_deg", "frequency_cycles_per_rev", "phase_deg",
      "verdict_frequency", "verdict_amplitude", "verdict_phase"]]'''),
        ("md", "Without gravity the elastic-energy posture should be close to, but not the same as, the potential-energy one:"),
        ("code", '''import matplotlib.pyplot as plt
p = study.to_pandas()
fig, ax = plt.subplots(figsize=(7, 3.5))
for name, rows in p.groupby("hypothesis", sort=False):
    ax.plot(rows.target_angle_deg, rows.delta_ps_deg, label=name)
ax.set_xlabel("target angle [deg]"); ax.set_ylabel("Delta-PS [deg]"); ax.legend()
# The same curve, target by target, from the function itself (no study): the test compares.
params = wristlab.Parameters.preset("mean")
direct = [float(np.degrees(least_elastic_energy(params, t)["posture"][0])) for t in wristlab.targets()]
elastic = p[p.hypothesis == "elastic_energy"].delta_ps_deg.to_numpy()
print("largest difference study - direct:", np.max(np.abs(elastic - direct)), "deg")
(out / "results.json").write_text(json.dumps({"direct_delta_ps_deg": direct,
                                              "study_delta_ps_deg": elastic.tolist(),
                                              "potential_energy": fits.iloc[1][["amplitude_deg", "phase_deg"]].astype(float).tolist()}))'''),
    ],
    "chapter2-torques.ipynb": [
        ("md", """# The Chapter 2 torque analysis of a recording

Chapter 2 asks which elements of the model (inertia, damping, stiffness, gravity) the torques of
a wrist movement come from. This notebook makes a recording (a simulated 0.5 s movement after a
still second, sampled at 300 Hz like the trakSTAR), analyses it as `wristlab analyze-torques
--recording FILE --params mean` does, and plots the per-element torques from inverse dynamics."""),
        ("code", SETUP),
        ("code", '''t, q, qd, qdd, tau = wristlab.simulate("mean", end_deg=[10, -15, 5], duration=0.5, settle=0.8, dt=1 / 300)
still = np.arange(1, 301) / 300.0   # one still second before the movement
t_all = np.concatenate([still - still[-1] - 1 / 300 + t[0], t]) + 1.0
q_all = np.vstack([np.repeat(q[:1], len(still), axis=0), q])
recording = out / "recording.csv"
np.savetxt(recording, np.column_stack([t_all, q_all]), delimiter=",", header="time,alpha,beta,gamma", comments="")
print(recording, len(t_all), "samples")'''),
        ("code", '''analysis = wristlab.analyze_torques(recording, params="mean", out=out / "torques")
movements = analysis.to_pandas()
movements.T.head(40)'''),
        ("md", "The per-element torques of the same recording from inverse dynamics on its angles (Eq. 2-2):"),
        ("code", '''import matplotlib.pyplot as plt
torques = wristlab.inverse_dynamics("mean", q, qd, qdd)
fig, axes = plt.subplots(1, 3, figsize=(12, 3.2), sharex=True)
for j, (ax, joint) in enumerate(zip(axes, ["PS (alpha)", "FE (beta)", "RUD (gamma)"])):
    for name in ["acceleration", "damping", "stiffness", "gravity", "total"]:
        ax.plot(t, torques[name][:, j], label=name)
    ax.set_title(joint); ax.set_xlabel("time [s]")
axes[0].set_ylabel("torque [N m]"); axes[-1].legend(fontsize=8)
fig.tight_layout()
(out / "results.json").write_text(json.dumps({"recording": str(recording), "summary": analysis.summary}, default=float))'''),
    ],
    "tremor-orthosis.ipynb": [
        ("md", """# Tremor and an orthosis's damping, against the 4-12 Hz band

Essential tremor lies at about 4-12 Hz. The passive wrist's modes (`wristlab modes`) say where its
resonances are; an orthosis adds stiffness and damping to the joints. This notebook finds the
modes at rest, the pointing direction's response to a torque across the band, and picks the
smallest orthosis damping (the same at each joint) that halves the worst gain in the band."""),
        ("code", SETUP),
        ("code", '''modes = wristlab.modes("mean")
{k: modes[k] for k in ("natural_frequency_hz", "damping_ratio", "kind")}'''),
        ("code", '''band = np.linspace(4, 12, 81)
def worst_gain(damping):
    p = wristlab.Parameters.from_dict({"preset": "mean", "orthosis": {"B_aa": damping, "B_bb": damping, "B_gg": damping}})
    r = wristlab.frequency_response(p, (0, 0, 0), band)
    return float(np.max(np.linalg.norm(r["pointing"], axis=1)))
dampings = [0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5]
gains = [worst_gain(b) for b in dampings]
chosen = next(b for b, g in zip(dampings, gains) if g <= gains[0] / 2)
print("worst pointing gain in 4-12 Hz [rad/(N m)]:", dict(zip(dampings, np.round(gains, 4))))
print("smallest damping that halves it:", chosen, "N m s/rad")'''),
        ("code", '''import matplotlib.pyplot as plt
wide = np.linspace(0.5, 20, 196)
fig, ax = plt.subplots(figsize=(7, 3.5))
for b in (0.0, chosen):
    p = wristlab.Parameters.from_dict({"preset": "mean", "orthosis": {"B_aa": b, "B_bb": b, "B_gg": b}})
    r = wristlab.frequency_response(p, (0, 0, 0), wide)
    ax.semilogy(wide, np.linalg.norm(r["pointing"], axis=1), label=f"orthosis B = {b} N m s/rad")
ax.axvspan(4, 12, color="0.9"); ax.set_xlabel("frequency [Hz]"); ax.set_ylabel("pointing gain [rad/(N m)]"); ax.legend()
p = wristlab.Parameters.from_dict({"preset": "mean", "orthosis": {"B_aa": chosen, "B_bb": chosen, "B_gg": chosen}})
braced = wristlab.modes(p)
tremor = wristlab.simulate_tremor(p, amplitude_nm=[0, 0.01, 0.01], band_hz=[4, 12], duration=2, transient=1)
print("pointing peak with the orthosis, 0.01 N m band torque:", np.degrees(tremor["pointing_peak"]), "deg")
(out / "results.json").write_text(json.dumps({"chosen_damping": chosen, "gains": gains,
    "natural_frequency_hz": modes["natural_frequency_hz"].tolist(),
    "braced_natural_frequency_hz": braced["natural_frequency_hz"].tolist()}))'''),
    ],
}


def notebook(cells):
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"},
                   "language_info": {"name": "python"}}
    nb.cells = [nbformat.v4.new_markdown_cell(src) if kind == "md" else nbformat.v4.new_code_cell(src)
                for kind, src in cells]
    for k, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{k}"
    return nbformat.writes(nb) + "\n"


def main():
    check = "--check" in sys.argv[1:]
    stale = []
    OUT.mkdir(parents=True, exist_ok=True)
    for name, cells in NOTEBOOKS.items():
        text = notebook(cells)
        path = OUT / name
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
        else:
            path.write_text(text)
    if stale:
        print("stale notebooks (run scripts/make_notebooks.py):", ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
