"""wristlab.ucm(): the UCM analysis on trials of a known covariance, its shapes and its errors."""
import numpy as np
import pytest

import wristlab

POSTURE = np.array([0.1, -0.2, 0.15])


def frame(q):
    """Unit null vector of the screen Jacobian at q (by central differences) and a range basis."""
    h = 1e-6
    J = np.column_stack([(wristlab.screen_coordinates(q + h * np.eye(3)[k]) -
                          wristlab.screen_coordinates(q - h * np.eye(3)[k])) / (2 * h) for k in range(3)])
    e = np.cross(J[0], J[1])
    e /= np.linalg.norm(e)
    r1 = np.cross(e, [1.0, 0.0, 0.0])
    r1 /= np.linalg.norm(r1)
    return e, r1, np.cross(e, r1)


def test_null_space_variance_gives_dv_three_and_range_variance_minus_one_and_a_half():
    e, r1, r2 = frame(POSTURE)
    z = np.array([0.01, -0.01, 0.02, -0.02, 0.005, -0.005])  # symmetric: the mean is POSTURE
    along = POSTURE + z[:, None] * e
    across = POSTURE + z[:, None] * r1 + np.roll(z, 2)[:, None] * r2
    # One time sample each; the central-difference Jacobian agrees with the library's to ~1e-10,
    # which moves dv by that squared times the variance ratio: 1e-6 is generous.
    assert wristlab.ucm(along[:, None, :])["dv"][0] == pytest.approx(3.0, abs=1e-6)
    assert wristlab.ucm(across[:, None, :])["dv"][0] == pytest.approx(-1.5, abs=1e-6)


def test_gaussian_trials_within_sampling_error_and_shapes():
    rng = np.random.default_rng(4)
    e, r1, r2 = frame(POSTURE)
    su, s1, s2, n, targets, t = 0.02, 0.005, 0.01, 2000, 3, 4
    d = (su * rng.standard_normal((targets, n, t, 1)) * e + s1 * rng.standard_normal((targets, n, t, 1)) * r1 +
         s2 * rng.standard_normal((targets, n, t, 1)) * r2)
    out = wristlab.ucm(POSTURE + d)
    assert out["v_ucm"].shape == (targets, t) and out["pooled"]["dv"].shape == (t,)
    # Four sampling SDs (2 s^4 / N per variance; the pooled estimate has targets * N trials).
    assert np.all(np.abs(out["v_ucm"] - su**2) < 4 * su**2 * np.sqrt(2 / n))
    sd_ort = 0.5 * np.sqrt(2 * (s1**4 + s2**4) / (targets * n))
    assert np.all(np.abs(out["pooled"]["v_ort"] - 0.5 * (s1**2 + s2**2)) < 4 * sd_ort)
    one = wristlab.ucm(POSTURE + d[0])
    assert one["dv"].shape == (t,) and "pooled" not in one
    np.testing.assert_array_equal(one["v_ucm"], out["v_ucm"][0])
    # ddof = 1 scales the variances by N / (N - 1); the dvz formula holds.
    np.testing.assert_allclose(wristlab.ucm(POSTURE + d[0], ddof=1)["v_ucm"], one["v_ucm"] * n / (n - 1), rtol=1e-12)
    np.testing.assert_allclose(one["dvz"], 0.5 * np.log((one["dv"] + 1.5) / (3 - one["dv"])), rtol=1e-10)


def test_coincident_trials_give_nan_without_error():
    out = wristlab.ucm(np.zeros((5, 2, 3)))
    assert np.all(out["v_tot"] == 0) and np.all(np.isnan(out["dv"])) and np.all(np.isnan(out["dvz"]))


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="trials: expected shape"):
        wristlab.ucm(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="at least 2"):
        wristlab.ucm(np.zeros((1, 4, 3)))
    bad = np.zeros((3, 4, 3))
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match=r"trials\[1, 2, 0\]"):
        wristlab.ucm(bad)
    with pytest.raises(ValueError, match="ddof"):
        wristlab.ucm(np.zeros((3, 4, 3)), ddof=2)
    with pytest.raises(ValueError, match="real numbers"):
        wristlab.ucm(np.array([["a"] * 3] * 2))


def test_study_variability_tables_as_dataframes():
    config = {"study": "py-trials", "targets": {"count": 3},
              "hypotheses": {"run": ["work"]},
              "trials": {"count": 4, "c_sdn": 0.1, "bootstrap": 20}}
    r = wristlab.run_study(config, threads=1)
    end = r.to_pandas("variability_end")
    assert list(end["target_angle_deg"]) == ["0", "120", "240", "pooled"]
    assert list(end["trials"]) == [4, 4, 4, 12]
    series = r.to_pandas("variability")
    assert len(series) == 4 * 101  # three targets and the pooled rows at 101 normalised times
    assert series["v_tot"].iloc[0] == 0.0  # t = 0: every trial starts at rest at neutral
    pooled = r.summary["variability"]["points"][0]["work"]
    assert len(pooled["pooled_series"]["dv"]) == 101 and len(pooled["dv_end"]) == 3
    # The pooled series at t = 1 is the pooled end (the same sums).
    assert pooled["pooled_series"]["v_ucm"][-1] == pytest.approx(pooled["pooled_end"]["v_ucm"], rel=1e-15)
    with pytest.raises(ValueError, match="no trials"):
        wristlab.run_study({"study": "p", "targets": {"count": 3}, "hypotheses": {"run": ["work"]}},
                           threads=1).to_pandas("variability")
