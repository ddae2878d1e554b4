"""The model from Python against the command line (the same numbers to the last bit where the
code path is the same) and against independent numbers (Table 2-3, analytic cases)."""

import math

import numpy as np
import pytest

import wristlab
from conftest import ROOT, cli_error, read_columns, run_cli

JOINTS = ("alpha", "beta", "gamma")
COMPONENTS = ("acceleration", "velocity_product", "damping", "stiffness", "gravity", "total")


def test_presets_are_table_2_3():
    table = read_columns(ROOT / "data" / "table-2-3-parameters.csv")
    for column in ("male", "female"):
        p = wristlab.Parameters.preset(column).to_dict()
        for name, value in zip(table["parameter"], table[column]):
            assert p[name] == value, (column, name)
    mean = wristlab.Parameters.preset("mean")
    male, female = wristlab.Parameters.preset("male"), wristlab.Parameters.preset("female")
    # The mean column is (male + female) / 2; one rounding of each sum.
    assert mean.K_aa == pytest.approx((male.K_aa + female.K_aa) / 2, rel=1e-15)


def test_dict_and_file_give_the_same_parameters(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text('preset = "male"\nK_aa = 0.8\nB_bb_scale = 2\n')
    from_file = wristlab.Parameters.from_toml(str(f))
    from_dict = wristlab.Parameters.from_dict({"preset": "male", "K_aa": 0.8, "B_bb_scale": 2})
    assert from_file == from_dict
    assert from_dict.K_aa == 0.8
    assert from_dict.B_bb == 2 * wristlab.Parameters.preset("male").B_bb
    # Round trip through a dict, and a changed copy.
    assert wristlab.Parameters.from_dict(from_dict.to_dict()) == from_dict
    scaled = from_dict.with_values(K_aa_scale=3, m=0.5)
    assert scaled.K_aa == 3 * 0.8 and scaled.m == 0.5 and scaled.K_bb == from_dict.K_bb
    assert np.array_equal(scaled.K, scaled.K.T)


def test_parameter_errors_are_the_command_lines(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('preset = "mean"\nK_zz = 1\n')
    expected = cli_error("inverse-dynamics", "--params", f, "--input", "-")
    with pytest.raises(ValueError) as e:
        wristlab.Parameters.from_toml(str(f))
    assert str(e.value) == expected
    assert expected.startswith(f"{f}:2:1: unknown key 'K_zz' (valid: preset, m, m_scale")
    with pytest.raises(ValueError, match=r"^<dict>: unknown key 'K_zz' \(valid: preset, m, m_scale"):
        wristlab.Parameters.from_dict({"K_zz": 1})
    with pytest.raises(ValueError, match="K_aa_scale' must be a positive factor"):
        wristlab.Parameters.preset("mean").with_values(K_aa_scale=-1)
    with pytest.raises(ValueError, match="unknown preset|valid"):
        wristlab.Parameters.preset("child")


def random_states(n, seed=11):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, (n, 3)), rng.uniform(-3.0, 3.0, (n, 3)), rng.uniform(-30.0, 30.0, (n, 3))


@pytest.fixture(scope="module")
def cli_torques(tmp_path_factory):
    """200 random states and the command line's torques for them, per approximation."""
    q, qd, qdd = random_states(200)
    d = tmp_path_factory.mktemp("id")
    states = d / "states.csv"
    with open(states, "w") as f:
        f.write(",".join(f"{j}{s}" for s in ("", "_dot", "_ddot") for j in JOINTS) + "\n")
        for row in np.hstack([q, qd, qdd]):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    out = {}
    for a in ("full", "no-velocity", "linearized", "decoupled"):
        _, text, _ = run_cli("inverse-dynamics", "--params", "male", "--approximation", a, "--input", states)
        cols = read_columns(text)
        out[a] = {c: np.column_stack([cols[f"{c}_{j}"] for j in JOINTS]) for c in COMPONENTS}
    return q, qd, qdd, out


def test_inverse_dynamics_is_the_command_lines_to_the_last_bit(cli_torques):
    q, qd, qdd, expected = cli_torques
    p = wristlab.Parameters.preset("male")
    for a, components in expected.items():
        got = wristlab.inverse_dynamics(p, q, qd, qdd, approximation=a)
        for c in COMPONENTS:
            assert got[c].shape == (200, 3)
            assert np.array_equal(got[c], components[c]), (a, c)
    # One state of shape (3,) gives arrays of shape (3,).
    one = wristlab.inverse_dynamics("male", q[7], qd[7], qdd[7])
    assert one["total"].shape == (3,)
    assert np.array_equal(one["total"], expected["full"]["total"][7])


def test_inverse_dynamics_of_1e5_states(cli_torques):
    q, qd, qdd, expected = cli_torques
    reps = 500  # 200 states x 500 = 10^5
    got = wristlab.inverse_dynamics("male", np.tile(q, (reps, 1)), np.tile(qd, (reps, 1)), np.tile(qdd, (reps, 1)))
    assert got["total"].shape == (100_000, 3)
    assert np.array_equal(got["total"], np.tile(expected["full"]["total"], (reps, 1)))


def test_inputs_convert_from_lists_and_other_real_dtypes(cli_torques):
    q, qd, qdd, expected = cli_torques
    # float32 and integers are converted to float64 (exactly, for the integers).
    ints = wristlab.inverse_dynamics("male", [[1, 0, 0]], [[0, 2, 0]], [[0, 0, 3]])["total"]
    floats = wristlab.inverse_dynamics("male", [[1.0, 0, 0]], [[0, 2.0, 0]], [[0, 0, 3.0]])["total"]
    assert np.array_equal(ints, floats)
    # A Fortran-ordered (non-contiguous rows) array gives the same numbers.
    got = wristlab.inverse_dynamics("male", np.asfortranarray(q), qd, qdd)["total"]
    assert np.array_equal(got, expected["full"]["total"])


@pytest.mark.parametrize("q, message", [
    (np.zeros((4, 2)), "q: expected shape (3,) or (N, 3) (alpha, beta, gamma), got (4, 2)"),
    (np.zeros(4), "q: expected shape (3,) or (N, 3) (alpha, beta, gamma), got (4,)"),
    (np.zeros((2, 3, 1)), "q: expected shape (3,) or (N, 3) (alpha, beta, gamma), got (2, 3, 1)"),
    (np.zeros((2, 3), dtype=complex), "q: expected real numbers, got dtype complex128"),
    (np.array([["a", "b", "c"]]), "q: expected real numbers, got dtype <U1"),
    (np.zeros((2, 3), dtype=bool), "q: expected real numbers, got dtype bool"),
    (np.array([[0.0, 0.0, 0.0], [0.0, math.nan, 0.0]]), "q row 1, column 'beta': nan is not finite"),
    (np.array([0.0, 0.0, math.inf]), "q, column 'gamma': inf is not finite"),
])
def test_bad_arrays_are_refused_with_a_clear_value_error(q, message):
    with pytest.raises(ValueError) as e:
        wristlab.inverse_dynamics("mean", q, np.zeros((2, 3)), np.zeros((2, 3)))
    assert str(e.value) == message


def test_mismatched_shapes_and_bad_names_are_refused():
    with pytest.raises(ValueError, match=r"^q, qd and qdd must have the same shape$"):
        wristlab.inverse_dynamics("mean", np.zeros((2, 3)), np.zeros((3, 3)), np.zeros((2, 3)))
    expected = cli_error("inverse-dynamics", "--approximation", "exact", "--input", "-")
    with pytest.raises(ValueError) as e:
        wristlab.inverse_dynamics("mean", np.zeros(3), np.zeros(3), np.zeros(3), approximation="exact")
    assert str(e.value) == expected
    with pytest.raises(ValueError, match="params: expected Parameters"):
        wristlab.inverse_dynamics(3, np.zeros(3), np.zeros(3), np.zeros(3))


@pytest.fixture(scope="module")
def cli_simulation(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "sim.csv"
    run_cli("simulate", "--params", "female", "--start-deg", "5,0,-3", "--end-deg", "10,-15,5", "--duration", "0.4",
            "--settle", "0.2", "--output", out)
    return read_columns(out)


def test_simulate_is_the_command_lines_to_the_last_bit(cli_simulation):
    c = cli_simulation
    t, q, qd, qdd, tau = wristlab.simulate("female", start_deg=[5, 0, -3], end_deg=[10, -15, 5], duration=0.4,
                                           settle=0.2)
    assert np.array_equal(t, c["time"])
    for got, suffix in ((q, ""), (qd, "_dot"), (qdd, "_ddot")):
        assert np.array_equal(got, np.column_stack([c[j + suffix] for j in JOINTS]))
    assert np.array_equal(tau, np.column_stack([c["tau_" + j] for j in JOINTS]))
    # forward_acceleration is the simulation's: the same numbers again.
    assert np.array_equal(wristlab.forward_acceleration("female", q, qd, tau), qdd)
    # The planned movement's minimum-jerk angles are the command line's *_planned columns.
    start, end = np.radians([5, 0, -3]), np.radians([10, -15, 5])
    planned, _, _ = wristlab.minimum_jerk(start, end, 0.4, t)
    assert np.array_equal(planned, np.column_stack([c[j + "_planned"] for j in JOINTS]))


def test_simulate_a_torque_series_as_the_command_line(tmp_path):
    tau = np.array([[0.0, 0.01, -0.02, -0.1], [0.3, 0.0, 0.02, -0.15], [0.5, 0.0, 0.0, -0.12]])
    f = tmp_path / "tau.csv"
    f.write_text("time,tau_alpha,tau_beta,tau_gamma\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in tau))
    _, text, _ = run_cli("simulate", "--params", "mean", "--torque-file", f, "--settle", "0.1", "--dt", "0.002")
    c = read_columns(text)
    t, q, _, _, applied = wristlab.simulate("mean", torques=tau, settle=0.1, dt=0.002)
    assert np.array_equal(t, c["time"])
    assert np.array_equal(q, np.column_stack([c[j] for j in JOINTS]))
    assert np.array_equal(applied, np.column_stack([c["tau_" + j] for j in JOINTS]))
    with pytest.raises(ValueError, match="give either end_deg"):
        wristlab.simulate("mean")
    with pytest.raises(ValueError, match="torque series sample 1: time must increase strictly"):
        wristlab.simulate("mean", torques=[[0, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"torques: expected shape \(N, 4\)"):
        wristlab.simulate("mean", torques=[[0, 0, 0]])


def test_mass_matrix_times_acceleration_is_the_acceleration_torque(cli_torques):
    q, _, qdd, expected = cli_torques
    M = wristlab.mass_matrix("male", q)
    assert M.shape == (200, 3, 3)
    assert np.array_equal(M, np.transpose(M, (0, 2, 1)))
    # M qdd summed in another order than the library's: a few ulps of |M| |qdd| (<= ~1 N m).
    assert np.allclose(np.einsum("nij,nj->ni", M, qdd), expected["full"]["acceleration"], rtol=0, atol=1e-14)
    assert wristlab.mass_matrix("male", q[0]).shape == (3, 3)


def test_minimum_jerk_is_the_quintic():
    start, end, T = np.array([0.1, -0.2, 0.0]), np.array([0.3, 0.1, -0.2]), 0.5
    t = np.linspace(-0.1, 0.6, 15)
    q, qd, qdd = wristlab.minimum_jerk(start, end, T, t)
    tau = np.clip(t / T, 0, 1)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / T
    # Polynomials evaluated in another order: round-off of a few 1e-16 rad (and / T, / T^2).
    assert np.allclose(q, start + np.outer(s, end - start), rtol=0, atol=1e-15)
    assert np.allclose(qd, np.outer(sd, end - start), rtol=0, atol=1e-14)
    assert np.array_equal(qdd[0], np.zeros(3)) and np.array_equal(qdd[-1], np.zeros(3))
    one, _, _ = wristlab.minimum_jerk(start, end, T, T / 2)
    assert one.shape == (3,)
    assert np.allclose(one, (start + end) / 2, rtol=0, atol=1e-15)
    with pytest.raises(ValueError):
        wristlab.minimum_jerk(start, end, 0.0, t)


def test_pointing_direction_and_screen_coordinates():
    assert np.array_equal(wristlab.pointing_direction([0.0, 0.0, 0.0]), [0.0, -1.0, 0.0])
    q, _, _ = random_states(50)
    p = wristlab.pointing_direction(q)
    assert p.shape == (50, 3)
    assert np.allclose(np.linalg.norm(p, axis=1), 1.0, rtol=0, atol=1e-15)  # unit vectors, to round-off
    xy = wristlab.screen_coordinates(q)
    assert xy.shape == (50, 2)
    assert np.array_equal(xy, np.column_stack([-p[:, 0], p[:, 2]]))  # Eq. 3-1/3-2 with C = 1
    # Pure FE: x_s = -sin(beta) (flexion turns the hand about the vertical axis, to the left on
    # the screen), pure RUD: y_s = -sin(gamma) (ulnar deviation points down); Figure 3-4.
    assert wristlab.screen_coordinates([0.0, 0.3, 0.0]) == pytest.approx([-math.sin(0.3), 0.0], abs=1e-16)
    assert wristlab.screen_coordinates([0.0, 0.0, 0.2]) == pytest.approx([0.0, -math.sin(0.2)], abs=1e-16)


def test_targets_and_the_postures_that_point_at_them():
    ts = wristlab.targets(72, 15)
    assert [t.angle_deg for t in ts] == [5.0 * k for k in range(72)]
    r = math.radians(15)
    for t in ts:
        th = math.radians(t.angle_deg)
        # Section 3.2.2: (x_s, y_s) = sin(R) (sin theta, cos theta); round-off of sin and cos.
        assert t.screen == pytest.approx([math.sin(r) * math.sin(th), math.sin(r) * math.cos(th)], abs=1e-16)
        assert np.linalg.norm(t.direction) == pytest.approx(1.0, abs=1e-15)
        for alpha in (-0.3, 0.0, 0.4):
            q = wristlab.posture_for(t, alpha)
            assert q[0] == alpha
            # Eq. 3-7/3-8 invert Eq. 3-1/3-2: back to the target's point to round-off.
            assert wristlab.screen_coordinates(q) == pytest.approx(t.screen, abs=1e-15)
    with pytest.raises(ValueError, match="posture_for: no posture with alpha = 1.5707963267948966 rad"):
        wristlab.posture_for(wristlab.Target(90.0, 15.0), math.pi / 2)
    with pytest.raises(ValueError, match=r"target radius must be in \(0, 90\) deg"):
        wristlab.targets(4, 95)
    with pytest.raises(ValueError, match="target count must be at least 1"):
        wristlab.targets(0)


LIMITS = {"theta_minus_deg": [-70, -60, -25], "k_plus": [14, 8, 11], "width_deg": [8, 12, 6]}


def test_stiffness_limits_round_trip_through_dicts_and_files(tmp_path):
    p = wristlab.Parameters.from_dict({"preset": "male", "stiffness_limits": LIMITS})
    d = p.to_dict()
    assert d["stiffness_limits.k_plus"] == [14, 8, 11]
    assert d["stiffness_limits.k_minus"] == [10, 10, 10]  # a key left out keeps its default
    assert wristlab.Parameters.from_dict(d) == p
    f = tmp_path / "p.toml"
    f.write_text('preset = "male"\n[stiffness_limits]\ntheta_minus_deg = [-70, -60, -25]\n'
                 'k_plus = [14, 8, 11]\nwidth_deg = [8, 12, 6]\n')
    assert wristlab.Parameters.from_toml(str(f)) == p
    # Absent: the linear model, which is not equal to the defaults turned on.
    linear = wristlab.Parameters.preset("male")
    assert not any(k.startswith("stiffness_limits") for k in linear.to_dict())
    assert linear.stiffness_limits is None and p.stiffness_limits["width_deg"] == [8, 12, 6]
    assert linear != wristlab.Parameters.from_dict({"preset": "male", "stiffness_limits": {}})
    changed = p.with_values(stiffness_limits={"k_minus": [5, 6, 7]})
    assert changed.to_dict()["stiffness_limits.k_minus"] == [5, 6, 7]
    assert changed.to_dict()["stiffness_limits.k_plus"] == [14, 8, 11]
    one = linear.with_values(**{"stiffness_limits.k_plus_beta": 12})
    assert one.to_dict()["stiffness_limits.k_plus"] == [10, 12, 10]
    with pytest.raises(ValueError, match="stiffness_limits.width_deg': beta = 0 deg must be positive"):
        wristlab.Parameters.from_dict({"stiffness_limits": {"width_deg": [10, 0, 10]}})
    with pytest.raises(ValueError, match="unknown key 'stiffness_limits.k_up'"):
        wristlab.Parameters.from_dict({"stiffness_limits": {"k_up": [1, 1, 1]}})


def test_stiffness_is_the_gradient_of_its_energy_and_the_inverse_dynamics_component():
    p = wristlab.Parameters.from_dict({"stiffness_limits": LIMITS})
    q = np.array([[0.0, 0.0, 0.0], [0.3, -0.5, 0.2], [-1.1, 1.2, 0.45], [1.3, -0.9, -0.35]])
    s = wristlab.stiffness(p, q)
    assert s["torque"].shape == (4, 3) and s["stiffness"].shape == (4, 3, 3) and s["energy"].shape == (4,)
    one = wristlab.stiffness(p, q[2])
    assert one["torque"].shape == (3,) and one["stiffness"].shape == (3, 3) and isinstance(one["energy"], float)
    # At neutral the measured K, no torque, no energy (exactly: phi and its derivatives vanish).
    assert np.abs(s["stiffness"][0] - p.K).max() < 1e-12
    assert np.abs(s["torque"][0]).max() == 0 and s["energy"][0] == 0
    # Central differences, h = 1e-5 rad: truncation ~h^2 k / s^2 ~ 1e-7 N m at most, rounding
    # ~1e-11: 1e-6 relative to the larger of the value and 1.
    h = 1e-5
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = h
        grad = (wristlab.stiffness(p, q + dq)["energy"] - wristlab.stiffness(p, q - dq)["energy"]) / (2 * h)
        assert np.allclose(grad, s["torque"][:, j], rtol=1e-6, atol=1e-6)
        column = (wristlab.stiffness(p, q + dq)["torque"] - wristlab.stiffness(p, q - dq)["torque"]) / (2 * h)
        assert np.allclose(column, s["stiffness"][:, :, j], rtol=1e-6, atol=1e-6)
    torques = wristlab.inverse_dynamics(p, q, np.zeros_like(q), np.zeros_like(q))
    assert np.array_equal(torques["stiffness"], s["torque"])
    # Linear: K q, K and q^T K q / 2.
    linear = wristlab.stiffness("mean", q)
    K = wristlab.Parameters.preset("mean").K
    assert np.allclose(linear["torque"], q @ K.T, rtol=1e-15, atol=1e-15)
    assert np.allclose(linear["energy"], 0.5 * np.einsum("ni,ij,nj->n", q, K, q), rtol=1e-14)
