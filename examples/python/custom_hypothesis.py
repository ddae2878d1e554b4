"""A hypothesis of one's own in Python, compared with the built-in ones: the final posture is
the one that points at the target with the least elastic energy 1/2 q^T K q (the potential
energy hypothesis without gravity), found on the curve of postures that point at the target
(Eq. 3-7/3-8).

Usage: python3 examples/python/custom_hypothesis.py [--out DIR]   (writes DIR/custom_hypothesis.png)
"""
import argparse
import pathlib

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

import wristlab

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/python-examples/custom_hypothesis")
out = pathlib.Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)


def least_elastic_energy(params, target):
    """Scans PS alpha over +-60 deg in 0.5 deg steps; the posture of least 1/2 q^T K q [J]."""
    alphas = np.radians(np.linspace(-60, 60, 241))
    postures = np.array([wristlab.posture_for(target, a) for a in alphas])
    costs = 0.5 * np.einsum("ni,ij,nj->n", postures, params.K, postures)
    best = int(np.argmin(costs))
    return {"posture": postures[best], "cost": float(costs[best])}


wristlab.register_hypothesis("elastic_energy", "least elastic energy 1/2 q^T K q, no gravity (example)",
                             least_elastic_energy)

study = wristlab.run_study({
    "study": "custom-hypothesis",
    "hypotheses": {"run": ["elastic_energy", "potential_energy", "path_length", "interaction"]},
})
fits = study.to_pandas("fits")
print(fits[["hypothesis", "amplitude_deg", "frequency_cycles_per_rev", "phase_deg",
            "verdict_frequency", "verdict_amplitude", "verdict_phase"]].to_string(index=False))

predictions = study.to_pandas()
fig, ax = plt.subplots(figsize=(7, 4))
for name, rows in predictions.groupby("hypothesis", sort=False):
    ax.plot(rows.target_angle_deg, rows.delta_ps_deg, label=name)
ax.set_xlabel("target angle [deg]")
ax.set_ylabel("Delta-PS [deg]")
ax.legend()
fig.tight_layout()
fig.savefig(out / "custom_hypothesis.png", dpi=100)
if matplotlib.get_backend().lower() != "agg":
    plt.show()
print(f"custom_hypothesis: {out / 'custom_hypothesis.png'}")
