"""The analyses of movements from Python against the command line's outputs, on small
synthetic studies (one or two subjects, few repetitions) so that they run in seconds."""

import json
import tomllib

import numpy as np
import pytest

import wristlab
from conftest import ROOT, cli_error, read_columns, run_cli

TORQUES = """study = "small-torques"
[synthetic]
repetitions = 1
seed = 5
[[subjects]]
name = "M1"
sex = "male"
parameters = { preset = "male", K_aa_scale = 1.1 }
"""

POINTING = """study = "small-pointing"
[synthetic]
hypothesis = "interaction"
radii_deg = [15.0]
repetitions = [4]
seed = 3
[spread]
count = 2
seed = 7
"""


def same_columns(got, expected):
    assert set(got) == set(expected)
    for name, column in expected.items():
        assert np.array_equal(np.asarray(got[name], dtype=column.dtype), column,
                              equal_nan=column.dtype != object), name


def test_analyze_torques_of_a_dict_is_the_command_line_of_the_file(tmp_path):
    config = tmp_path / "small-torques.toml"
    config.write_text(TORQUES)
    run_cli("analyze-torques", config, "--out", tmp_path / "cli", "--no-plots")
    r = wristlab.analyze_torques(tomllib.loads(TORQUES), out=str(tmp_path / "py"))
    same_columns(r.movements, read_columns(tmp_path / "cli" / "movements.csv"))
    assert (tmp_path / "py" / "movements.csv").read_text() == (tmp_path / "cli" / "movements.csv").read_text()
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())
    # What differs is where the config came from: its file name, and the subject's inline
    # parameter table, which a dict's TOML writes as a table of its own.
    for s in (expected, r.summary):
        s.pop("config")
        for subject in s["subjects"]:
            subject.pop("parameters_source")
    assert r.summary == expected
    assert len(r.to_pandas()) == len(r.movements["subject"]) > 0


def test_analyze_torques_of_one_recording_is_the_command_lines(tmp_path):
    config = tmp_path / "small-torques.toml"
    config.write_text(TORQUES)
    run_cli("synthesize", config, "--out", tmp_path / "rec")
    recording = sorted((tmp_path / "rec").glob("*.csv"))[0]
    run_cli("analyze-torques", "--recording", recording, "--params", "male", "--out", tmp_path / "cli", "--no-plots")
    r = wristlab.analyze_torques(str(recording), params="male")
    same_columns(r.movements, read_columns(tmp_path / "cli" / "movements.csv"))


def test_analyze_torques_errors_are_the_command_lines(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(TORQUES.replace("repetitions = 1", "repetitions = 0"))
    expected = cli_error("analyze-torques", bad, "--no-plots")
    with pytest.raises(ValueError) as e:
        wristlab.analyze_torques(str(bad))
    assert str(e.value) == expected
    missing = tmp_path / "none.csv"
    with pytest.raises(ValueError, match="none.csv"):
        wristlab.analyze_torques(str(missing))


def test_analyze_pointing_of_a_dict_is_the_command_line_of_the_file(tmp_path):
    config = tmp_path / "small-pointing.toml"
    config.write_text(POINTING)
    run_cli("analyze-pointing", config, "--out", tmp_path / "cli", "--no-plots")
    r = wristlab.analyze_pointing(tomllib.loads(POINTING))
    same_columns(r.movements, read_columns(tmp_path / "cli" / "movements.csv"))
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for s in (expected, r.summary):
        s.pop("run", None)
        s.pop("config", None)  # the file's name and text, which a dict does not have
    assert r.summary.keys() == expected.keys()
    assert r.summary["mean_of_subject_fits"] == expected["mean_of_subject_fits"]


def test_mat_files_written_by_scipy_read_through_the_column_mapping(tmp_path):
    """A recording saved with scipy.io.savemat (v5, at run time) under OpenSim's full-body names
    gives the torques of its CSV twin, with columns= or with the model's built-in names."""
    scipy_io = pytest.importorskip("scipy.io")
    recording = ROOT / "tests" / "data" / "mat" / "recording.csv"
    columns = read_columns(recording)
    mat = tmp_path / "arm.mat"
    scipy_io.savemat(mat, {"time": columns["time"], "pro_sup_r": columns["alpha"],
                           "wrist_flex_r": columns["beta"], "wrist_dev_r": columns["gamma"],
                           "subject": "M1"}, oned_as="column")
    reference = wristlab.analyze_torques(recording).movements
    mapped = wristlab.analyze_torques(mat, columns={"alpha": "pro_sup_r", "beta": "wrist_flex_r",
                                                    "gamma": "wrist_dev_r"}).movements
    named = wristlab.analyze_torques(mat, recordings={"opensim_coordinates": True,
                                                      "opensim_model": "full_body", "side": "r"}).movements
    def numbers(movements):  # all but the file's name
        return {k: v for k, v in movements.items() if k != "recording"}
    same_columns(numbers(mapped), numbers(reference))
    same_columns(numbers(named), numbers(reference))
    # A mapping naming a column the file lacks, and a sign that is not +-1: refused by name.
    with pytest.raises(ValueError, match="columns.alpha names column 'ps'"):
        wristlab.analyze_torques(mat, columns={"alpha": "ps"})
    with pytest.raises(ValueError, match="a sign is"):
        wristlab.analyze_torques(mat, columns={"alpha": "pro_sup_r"}, recordings={"signs": {"beta": 0.5}})


@pytest.mark.parametrize("command,config", [("analyze-torques", TORQUES), ("analyze-pointing", POINTING)])
def test_analyses_write_report_html_unless_told_not_to(tmp_path, command, config):
    """report.html beside report.md, with the analysis's figure and every section of report.md;
    [output] html = false leaves it out and config.toml records the choice."""
    path = tmp_path / "study.toml"
    path.write_text(config)
    run_cli(command, path, "--out", tmp_path / "on", "--no-plots")
    page = (tmp_path / "on" / "report.html").read_text()
    assert page.count("<figure>") == 1 and "<svg" in page
    headings = [line[3:].replace("`", "") for line in (tmp_path / "on" / "report.md").read_text().splitlines()
                if line.startswith("## ")]
    assert headings and all(h.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") in page for h in headings)
    assert tomllib.loads((tmp_path / "on" / "config.toml").read_text())["output"]["html"] is True
    path.write_text(config + "[output]\nhtml = false\n")
    run_cli(command, path, "--out", tmp_path / "off", "--no-plots")
    assert (tmp_path / "off" / "report.md").exists() and not (tmp_path / "off" / "report.html").exists()
    assert tomllib.loads((tmp_path / "off" / "config.toml").read_text())["output"]["html"] is False
