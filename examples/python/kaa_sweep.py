"""A sweep of the PS stiffness K_aa: how the Delta-PS curves of two hypotheses change when the
forearm's stiffness is scaled, plotted with matplotlib.

Usage: python3 examples/python/kaa_sweep.py [--out DIR]   (writes DIR/kaa_sweep.png)
"""
import argparse
import pathlib

import matplotlib
import matplotlib.pyplot as plt

import wristlab

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/python-examples/kaa_sweep")
out = pathlib.Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

# The config is the TOML's structure as a dict: 4 sweep points x 2 hypotheses x 72 targets.
scales = [0.5, 1.0, 2.0, 3.0]
study = wristlab.run_study({
    "study": "kaa-sweep",
    "hypotheses": {"run": ["potential_energy", "postural_effort"]},
    "sweep": {"K_aa_scale": scales},
})
predictions = study.to_pandas()
fits = study.to_pandas("fits")
print(fits[["label", "hypothesis", "amplitude_deg", "frequency_cycles_per_rev", "phase_deg"]].to_string(index=False))

fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
for ax, name in zip(axes, ["potential_energy", "postural_effort"]):
    for point, scale in enumerate(scales):
        rows = predictions[(predictions.hypothesis == name) & (predictions.sweep_point == point)]
        ax.plot(rows.target_angle_deg, rows.delta_ps_deg, label=f"K_aa x {scale}")
    ax.set_title(name)
    ax.set_xlabel("target angle [deg]")
axes[0].set_ylabel("Delta-PS [deg]")
axes[0].legend()
fig.tight_layout()
fig.savefig(out / "kaa_sweep.png", dpi=100)
if matplotlib.get_backend().lower() != "agg":
    plt.show()
print(f"kaa_sweep: {out / 'kaa_sweep.png'}")
