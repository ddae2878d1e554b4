#!/usr/bin/env python3
"""The tables of docs/tremor.md, from the command line: the resonances of each preset, the
pointing direction's tremor gain between 4 and 12 Hz at several postures and with several
orthoses, where the linear prediction and the nonlinear simulation part, and the modes and gains
with the large-angle stiffness.

Usage: scripts/tremor_survey.py [BUILD_DIR]   (default build/)"""

import csv
import io
import os
import subprocess
import sys
import tempfile

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
CLI = os.path.join(BUILD, "wristlab")


def run(*args):
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"wristlab {' '.join(map(str, args))}: {r.stderr}")
    return r.stdout


def rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def band_gain(params, posture):
    """Mean and peak of the pointing excursion per N m over 4-12 Hz, per input joint [deg/(N m)]."""
    table = rows(run("frequency-response", "--params", params, "--posture-deg", posture, "--from-hz", 4,
                     "--to-hz", 12, "--points", 81))
    out = {}
    for joint in ("alpha", "beta", "gamma"):
        m = [float(r["magnitude_deg_per_nm"]) for r in table if r["input"] == joint and r["output"] == "pointing"]
        out[joint] = (sum(m) / len(m), max(m))
    return out


def main():
    tmp = tempfile.mkdtemp()
    print("## Resonances at neutral\n")
    print("| preset | mode | kind | f_n [Hz] | zeta | f_d [Hz] | shape (alpha, beta, gamma) |")
    print("|---|---|---|---|---|---|---|")
    for preset in ("male", "female", "mean"):
        path = os.path.join(tmp, "m.csv")
        run("modes", "--params", preset, "--output", path)
        with open(path) as f:
            for r in csv.DictReader(f):
                shape = ", ".join(f"{float(r['shape_' + j]):.1f}" for j in ("alpha", "beta", "gamma"))
                print(f"| {preset} | {r['mode']} | {r['kind']} | {float(r['natural_frequency_hz']):.2f} | "
                      f"{float(r['damping_ratio']):.2f} | {float(r['damped_frequency_hz']):.2f} | ({shape}) |")

    print("\n## Pointing tremor gain over 4-12 Hz by posture (mean parameters)\n")
    print("Mean (peak) excursion of the pointing direction per N m of torque at each joint [deg/(N m)].\n")
    print("| posture (alpha, beta, gamma) [deg] | torque at PS | torque at FE | torque at RUD |")
    print("|---|---|---|---|")
    for posture in ("0,0,0", "-45,0,0", "45,0,0", "0,30,0", "0,-30,0", "0,0,20", "0,0,-20", "45,30,15"):
        g = band_gain("mean", posture)
        cells = " | ".join(f"{g[j][0]:.1f} ({g[j][1]:.1f})" for j in ("alpha", "beta", "gamma"))
        print(f"| {posture} | {cells} |")

    print("\n## Pointing tremor gain over 4-12 Hz with an orthosis (mean parameters, neutral)\n")
    print("| orthosis | torque at PS | torque at FE | torque at RUD |")
    print("|---|---|---|---|")
    braces = [("none", ""),
              ("K 1 N m/rad at FE and RUD", "K_bb = 1.0\nK_gg = 1.0\n"),
              ("K 2 N m/rad at FE and RUD", "K_bb = 2.0\nK_gg = 2.0\n"),
              ("B 0.05 N m s/rad at FE and RUD", "B_bb = 0.05\nB_gg = 0.05\n"),
              ("B 0.2 N m s/rad at FE and RUD", "B_bb = 0.2\nB_gg = 0.2\n"),
              ("K 1 and B 0.05 at every joint", "K_aa = 1.0\nK_bb = 1.0\nK_gg = 1.0\nB_aa = 0.05\nB_bb = 0.05\nB_gg = 0.05\n")]
    for name, table in braces:
        path = os.path.join(tmp, "o.toml")
        with open(path, "w") as f:
            f.write('preset = "mean"\n' + ("[orthosis]\n" + table if table else ""))
        g = band_gain(path, "0,0,0")
        cells = " | ".join(f"{g[j][0]:.1f} ({g[j][1]:.1f})" for j in ("alpha", "beta", "gamma"))
        print(f"| {name} | {cells} |")

    print("\n## Linear prediction and nonlinear simulation (mean, neutral, torque at FE and RUD, 6 Hz)\n")
    print("| amplitude [N m] | FE peak, simulated [deg] | FE peak, linear [deg] | pointing, simulated [deg] | pointing, linear [deg] | pointing ratio |")
    print("|---|---|---|---|---|---|")
    for a in (0.001, 0.01, 0.1, 0.4, 0.8, 1.2):
        text = run("tremor", "--params", "mean", "--posture-deg", "0,0,0", "--amplitude-nm", f"0,{a},{a}",
                   "--frequency-hz", 6, "--duration", 2, "--transient", 3)
        lines = {l.split()[0]: l.split() for l in text.splitlines() if l.startswith("  ")}
        fe, pt = lines["beta"], lines["pointing"]
        print(f"| {a} | {float(fe[1]):.3f} | {float(fe[3]):.3f} | {float(pt[1]):.3f} | {float(pt[3]):.3f} | "
              f"{float(pt[1]) / float(pt[3]):.3f} |")

    print("\n## Large-angle stiffness (mean parameters; data/nonlinear-stiffness-parameters.toml)\n")
    print("| posture (alpha, beta, gamma) [deg] | stiffness | f_n of the modes [Hz] | pointing gain, torque at PS | at FE | at RUD |")
    print("|---|---|---|---|---|---|")
    nonlinear = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                             "nonlinear-stiffness-parameters.toml")
    for posture in ("0,0,0", "0,30,0", "0,60,0", "0,-60,0", "0,0,-15", "60,0,0"):
        for name, params in (("linear", "mean"), ("large-angle", nonlinear)):
            path = os.path.join(tmp, "m.csv")
            run("modes", "--params", params, "--posture-deg", posture, "--output", path)
            with open(path) as f:
                freqs = ", ".join(f"{float(r['natural_frequency_hz']):.2f}" for r in csv.DictReader(f))
            g = band_gain(params, posture)
            cells = " | ".join(f"{g[j][0]:.1f} ({g[j][1]:.1f})" for j in ("alpha", "beta", "gamma"))
            print(f"| {posture} | {name} | {freqs} | {cells} |")


if __name__ == "__main__":
    main()
