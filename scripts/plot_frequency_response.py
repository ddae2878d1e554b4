#!/bin/sh
# Bode plot of `wristlab frequency-response`: magnitude (deg per N m, log-log) and phase (deg)
# from each input joint's torque to each joint's angle and to the pointing direction.
# Usage: scripts/plot_frequency_response.py RESPONSE.csv OUT.png
# Runs with the first Python that imports matplotlib (Debian's is /usr/bin/python3).
''':'
for py in /usr/bin/python3 python3 python; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c "import matplotlib" >/dev/null 2>&1; then
    exec "$py" "$0" "$@"
  fi
done
echo "plot_frequency_response: no Python with matplotlib found; no plot drawn" >&2
exit 1
'''
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

JOINTS = ["alpha", "beta", "gamma"]
LABELS = {"alpha": "PS (alpha)", "beta": "FE (beta)", "gamma": "RUD (gamma)", "pointing": "pointing direction"}
COLORS = {"alpha": "tab:blue", "beta": "tab:red", "gamma": "tab:green", "pointing": "black"}


def main(path, out):
    series = {}
    with open(path) as f:
        lines = f.read().splitlines()
    # A '#' line marks a response at an unstable rest (--allow-unstable): it goes in the title.
    notes = [line[1:].strip() for line in lines if line.startswith("#")]
    for row in csv.DictReader(line for line in lines if not line.startswith("#")):
        s = series.setdefault((row["input"], row["output"]), ([], [], []))
        s[0].append(float(row["frequency_hz"]))
        s[1].append(float(row["magnitude_deg_per_nm"]))
        s[2].append(float(row["phase_deg"]) if row["phase_deg"] else None)
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True, sharey="row")
    for col, inp in enumerate(JOINTS):
        mag, pha = axes[0][col], axes[1][col]
        for outp in JOINTS + ["pointing"]:
            f, m, p = series[(inp, outp)]
            style = "--" if outp == "pointing" else "-"
            mag.loglog(f, m, style, color=COLORS[outp], label=LABELS[outp])
            if outp != "pointing":
                pha.semilogx(f, p, color=COLORS[outp])
        mag.set_title("torque at " + LABELS[inp])
        mag.grid(True, which="both", alpha=0.3)
        pha.grid(True, which="both", alpha=0.3)
        pha.set_xlabel("frequency [Hz]")
        pha.set_yticks([-180, -90, 0, 90, 180])
        mag.axvspan(4, 12, color="0.9", zorder=0)  # the band of essential tremor
    axes[0][0].set_ylabel("magnitude [deg / N m]")
    axes[1][0].set_ylabel("phase [deg]")
    axes[0][2].legend(fontsize=8)
    title = "frequency response of the wrist at rest (shaded: 4-12 Hz)"
    if notes:
        title = "NOT A STEADY RESPONSE, unstable rest\n" + title
    fig.suptitle(title, color="red" if notes else "black")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_frequency_response.py RESPONSE.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
