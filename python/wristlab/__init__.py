"""wristlab: dynamics and control of wrist and forearm movements (Peaden 2013).

The model (parameters, kinematics, inverse and forward dynamics, minimum-jerk movements,
forward simulation), the redundancy study of Chapter 3 (targets, hypotheses, studies) and the
analyses of recorded movements, on the C++ core of the `wristlab` command line.

Angles are radians and everything else SI, except where a name ends in ``_deg``. Bad input
raises ValueError with the message the command line prints. docs/python.md is the guide.
"""

import csv
import io
import os
import subprocess
import sys

from ._wristlab import (  # noqa: F401  (the public API)
    Parameters,
    Target,
    __version__,
    forward_acceleration,
    frequency_response,
    hypotheses,
    inverse_dynamics,
    kalman_lqg,
    mass_matrix,
    minimum_jerk,
    minimum_variance,
    modes,
    pointing_direction,
    posture_for,
    predict,
    register_hypothesis,
    screen_coordinates,
    simulate,
    simulate_tremor,
    stiffness,
    targets,
    ucm,
)
from . import _wristlab

__all__ = [
    "Parameters", "Target", "StudyResult", "AnalysisResult", "forward_acceleration", "hypotheses",
    "inverse_dynamics", "mass_matrix", "minimum_jerk", "pointing_direction", "posture_for", "predict",
    "register_hypothesis", "screen_coordinates", "simulate", "targets", "run_study", "analyze_torques",
    "analyze_pointing", "modes", "frequency_response", "simulate_tremor", "stiffness", "ucm",
    "kalman_lqg", "minimum_variance", "share_dir",
]


def share_dir():
    """The folder with the ready configs (configs/), the thesis's reference data (data/) and the
    plot scripts (scripts/): the source tree for the package of a build folder, the package's
    own share/wristlab when installed with pip, P/share/wristlab under a CMake prefix P
    (WRISTLAB_DATA_DIR overrides it)."""
    return _wristlab._share_dir()


def _columns(csv_text):
    """The columns of a CSV table the library wrote, as NumPy arrays by header name: integers
    where every cell is one, floats where every cell is a number (17 significant digits, so
    the values are those of the file to the last bit; "nan" is NaN), strings otherwise."""
    import numpy as np

    rows = [r for r in csv.reader(io.StringIO(csv_text)) if r and not r[0].startswith("#")]
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in body]
        for kind in (int, float):
            try:
                columns[name] = np.array([kind(c) for c in cells], dtype=np.int64 if kind is int else np.float64)
                break
            except ValueError:
                continue
        else:
            columns[name] = np.array(cells, dtype=object)
    return columns


def _to_pandas(columns):
    import pandas  # type: ignore[import]

    return pandas.DataFrame(columns)


def _draw_plots(script, args):
    """Runs the project's plot script under this interpreter (as the command line does)."""
    path = os.path.join(_wristlab._share_dir(), "scripts", script)
    if not os.path.exists(path):
        print(f"run: no plots: {path} not found", file=sys.stderr)
        return False
    if subprocess.run([sys.executable, path, *args]).returncode != 0:
        print("run: the plot script failed (the numbers are written)", file=sys.stderr)
        return False
    return True


class StudyResult:
    """A finished redundancy study.

    summary: the content of summary.json as Python objects (every fit, verdict and target, and
    what produced them). predictions: the columns of predictions.csv as NumPy arrays
    (sweep_point, hypothesis, target_angle_deg, delta_ps_deg, alpha_deg, beta_deg, gamma_deg,
    cost, pointing_error_deg, status). fits: one row per (sweep point, hypothesis) as NumPy
    columns taken from the summary: sweep_point, label, hypothesis, the sine fit
    (amplitude_deg, frequency_cycles_per_rev, phase_deg, offset_deg, rms_residual_deg,
    r_squared, fit_status), peak_abs_delta_ps_deg, the verdicts (verdict_frequency,
    verdict_amplitude, verdict_phase), usable_targets, warning_targets, fitted_warning_targets
    (warned targets in the fit), failed_targets and the pointing errors. output_dir: where the outputs were written (when run_study was given `out`).
    trajectories: with `[output] trajectories` in the config, the columns of trajectories.csv
    (sweep_point, hypothesis, path, target_angle_deg, time_s, the joint angles, rates and
    torques, screen_x, screen_y); None otherwise.
    """

    def __init__(self, summary, predictions, output_dir=None, trajectories=None, variability=None,
                 variability_end=None):
        self.summary = summary
        self.predictions = predictions
        self.output_dir = output_dir
        self.fits = _fit_columns(summary)
        self.trajectories = trajectories
        self.variability = variability
        self.variability_end = variability_end

    _TABLES = ("predictions", "fits", "trajectories", "variability", "variability_end")

    def to_pandas(self, table="predictions"):
        """The predictions (or, with table="fits", "trajectories", "variability" or
        "variability_end", the fits, the movements, or the UCM analysis of a study with [trials]
        per target and normalised time or at the movement's end) as a pandas DataFrame."""
        if table not in self._TABLES:
            raise ValueError(f"table must be one of {', '.join(map(repr, self._TABLES))}, got {table!r}")
        if table == "trajectories" and self.trajectories is None:
            raise ValueError("this study wrote no trajectories (set [output] trajectories in its config)")
        if table.startswith("variability") and self.variability is None:
            raise ValueError("this study made no trials (set [trials] count in its config)")
        return _to_pandas({"predictions": self.predictions, "fits": self.fits, "trajectories": self.trajectories,
                           "variability": self.variability, "variability_end": self.variability_end}[table])

    def __repr__(self):
        return f"StudyResult(study={self.summary['study']!r}, predictions={len(self.predictions['status'])})"


# The fits table: (column, where it is in a summary's sweep[p].hypotheses[h]).
_FIT_COLUMNS = [
    ("amplitude_deg", ("fit", "amplitude_deg")),
    ("frequency_cycles_per_rev", ("fit", "frequency_cycles_per_rev")),
    ("phase_deg", ("fit", "phase_deg")),
    ("offset_deg", ("fit", "offset_deg")),
    ("rms_residual_deg", ("fit", "rms_residual_deg")),
    ("r_squared", ("fit", "r_squared")),
    ("fit_status", ("fit", "status")),
    ("peak_abs_delta_ps_deg", ("peak_abs_delta_ps_deg",)),
    ("verdict_frequency", ("verdict", "frequency")),
    ("verdict_amplitude", ("verdict", "amplitude")),
    ("verdict_phase", ("verdict", "phase")),
    ("usable_targets", ("usable_targets",)),
    ("warning_targets", ("warning_targets",)),
    ("fitted_warning_targets", ("fitted_warning_targets",)),
    ("failed_targets", ("failed_targets",)),
    ("pointing_error_mean_deg", ("pointing_error_mean_deg",)),
    ("pointing_error_max_deg", ("pointing_error_max_deg",)),
]


def _fit_columns(summary):
    """One row per (sweep point, hypothesis) of a study's summary, as columns."""
    import numpy as np

    columns = {"sweep_point": [], "label": [], "hypothesis": []}
    columns.update({name: [] for name, _ in _FIT_COLUMNS})
    for p, point in enumerate(summary["sweep"]):
        for h in point["hypotheses"]:
            columns["sweep_point"].append(p)
            columns["label"].append(point["label"])
            columns["hypothesis"].append(h["name"])
            for name, path in _FIT_COLUMNS:
                value = h
                for key in path:
                    value = value[key]
                columns[name].append(np.nan if value is None else value)
    return {k: np.array(v, dtype=object if v and isinstance(v[0], str) else None) for k, v in columns.items()}


def run_study(config, out=None, threads=None, plots=False):
    """Runs a redundancy study (Chapter 3), as `wristlab run` does.

    config: a study config file (path) or a dict with the TOML's structure (relative paths in
    it are relative to the working directory; errors name "<dict>" and the key). out: a folder
    to write the usual outputs into (predictions.csv, summary.json, report.md, config.toml);
    nothing is written without it. threads: worker threads (None or 0: one per hardware
    thread). plots: draw the plots into `out` with scripts/plot_study.py (needs matplotlib).
    Hypotheses registered with register_hypothesis can be named in hypotheses.run. Progress
    goes to sys.stderr for runs longer than a second; Ctrl-C (KeyboardInterrupt) stops the run.
    Returns a StudyResult.
    """
    if not isinstance(config, dict):
        config = os.fspath(config)
    if out is not None:
        out = os.fspath(out)
    r = _wristlab._run_study(config, out, threads)
    trajectories = _columns(r["trajectories_csv"]) if "trajectories_csv" in r else None
    variability = _columns(r["variability_csv"]) if "variability_csv" in r else None
    variability_end = _columns(r["variability_end_csv"]) if "variability_end_csv" in r else None
    result = StudyResult(r["summary"], _columns(r["predictions_csv"]), out, trajectories, variability, variability_end)
    if plots and out is not None:
        _draw_plots("plot_study.py", [os.path.join(out, "summary.json"), out])
        if variability is not None:
            _draw_plots("plot_variability.py", [out])
    return result


class AnalysisResult:
    """A finished analysis of movements: summary (its summary.json as Python objects) and
    movements (the columns of its movements.csv as NumPy arrays); to_pandas() gives the
    movements as a DataFrame."""

    def __init__(self, summary, movements):
        self.summary = summary
        self.movements = movements

    def to_pandas(self):
        """The movements as a pandas DataFrame."""
        return _to_pandas(self.movements)

    def __repr__(self):
        n = len(next(iter(self.movements.values()))) if self.movements else 0
        return f"AnalysisResult(movements={n})"


def _recordings(columns, recordings):
    """The [recordings] keys of columns= and recordings= as one dict (None: neither given)."""
    if columns is None and recordings is None:
        return None
    merged = dict(recordings or {})
    if columns is not None:
        if "columns" in merged:
            raise ValueError("give the column mapping once: columns= or recordings['columns']")
        merged["columns"] = columns
    return merged


def analyze_torques(config_or_recording, params="mean", degrees=False, out=None, plots=False,
                    columns=None, recordings=None):
    """The Chapter 2 torque analysis, as `wristlab analyze-torques` does: per-element torques
    (Eq. 2-3), interaction ratios (Eq. 2-4, 2-5) and approximation errors of each movement.

    config_or_recording: a torque-study config (a .toml path or a dict with its structure) or
    one recording (CSV: time,alpha,beta,gamma or two-sensor orientations; OpenSim .sto/.mot;
    MATLAB .mat), analysed with params (a preset name or parameter file) and, with
    degrees=True, angle columns without unit in degrees. columns: the file's names of the
    joint angles, {"alpha": "pro_sup_r", "beta": ..., "gamma": ...} (and "time");
    recordings: any other keys of a config's [recordings] table (signs, offsets_deg,
    opensim_coordinates, opensim_model, side, resample_hz, ...), which replace the config's.
    out: a folder for movements.csv, summary.json, report.md (nothing written without it);
    plots: draw them there with scripts/plot_torques.py. Returns an AnalysisResult.
    """
    if not isinstance(config_or_recording, dict):
        config_or_recording = os.fspath(config_or_recording)
    if out is not None:
        out = os.fspath(out)
    r = _wristlab._analyze_torques(config_or_recording, params, degrees, out,
                                   _recordings(columns, recordings))
    if plots and out is not None:
        _draw_plots("plot_torques.py", [out])
    return AnalysisResult(r["summary"], _columns(r["movements_csv"]))


def analyze_pointing(config, out=None, plots=False, columns=None, recordings=None):
    """The Section 3.2.1 pointing analysis, as `wristlab analyze-pointing` does: Delta-PS per
    outbound movement, drift-corrected target angles and each subject's sine fit.

    config: a pointing-study config (path or dict). out: a folder for its outputs (nothing
    written without it); plots: draw them there with scripts/plot_pointing.py. columns,
    recordings: the column mapping and other [recordings] keys, replacing the config's (as for
    analyze_torques). Returns an AnalysisResult (its summary holds the subjects' fits).
    """
    if not isinstance(config, dict):
        config = os.fspath(config)
    if out is not None:
        out = os.fspath(out)
    r = _wristlab._analyze_pointing(config, out, _recordings(columns, recordings))
    if plots and out is not None:
        _draw_plots("plot_pointing.py", [out])
    return AnalysisResult(r["summary"], _columns(r["movements_csv"]))
