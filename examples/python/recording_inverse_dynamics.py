"""Inverse dynamics of a recording loaded with NumPy: joint angles over time (a CSV with
columns time,alpha,beta,gamma in radians), differentiated twice, and the torque each element
of the model demands (Eq. 2-2), plotted per joint.

Without --recording, a recording is made first: a simulated 0.5 s movement (wristlab.simulate)
written as CSV, as a tracker's processed output would be.

Usage: python3 examples/python/recording_inverse_dynamics.py [--recording FILE] [--params mean] [--out DIR]
"""
import argparse
import pathlib

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

import wristlab

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--recording")
parser.add_argument("--params", default="mean")
parser.add_argument("--out", default="results/python-examples/recording_inverse_dynamics")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

recording = args.recording
if recording is None:
    t, q, _, _, _ = wristlab.simulate(args.params, end_deg=[10, -15, 5], duration=0.5, settle=0.3, dt=1 / 300)
    recording = out / "recording.csv"
    np.savetxt(recording, np.column_stack([t, q]), delimiter=",", header="time,alpha,beta,gamma", comments="")

data = np.genfromtxt(recording, delimiter=",", names=True)
t = data["time"]
q = np.column_stack([data["alpha"], data["beta"], data["gamma"]])
qd = np.gradient(q, t, axis=0)
qdd = np.gradient(qd, t, axis=0)
torques = wristlab.inverse_dynamics(args.params, q, qd, qdd)

peak = {name: np.abs(value).max(axis=0) for name, value in torques.items()}
for name, value in peak.items():
    print(f"{name:>16}: peak |torque| (alpha, beta, gamma) = {np.array2string(value, precision=4)} N m")

fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
for j, (ax, joint) in enumerate(zip(axes, ["PS (alpha)", "FE (beta)", "RUD (gamma)"])):
    for name, value in torques.items():
        ax.plot(t, value[:, j], label=name, linewidth=2 if name == "total" else 1)
    ax.set_ylabel(f"{joint} [N m]")
axes[-1].set_xlabel("time [s]")
axes[0].legend(fontsize=7, ncol=3)
fig.tight_layout()
fig.savefig(out / "recording_inverse_dynamics.png", dpi=100)
if matplotlib.get_backend().lower() != "agg":
    plt.show()
print(f"recording_inverse_dynamics: {out / 'recording_inverse_dynamics.png'}")
