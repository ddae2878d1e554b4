"""The stochastic optimal control solvers from Python: kalman_lqg against an independent Riccati
recursion and Kalman filter written here in NumPy, its expected cost against its own Monte Carlo
trials, and minimum_variance's constraints, optimality and refusals."""

import numpy as np
import pytest

import wristlab


def _plant(T=30, noisy=True):
    """A damped oscillator pushed by one command, position observed (nx = 2, nu = 1, ny = 1)."""
    dt = 0.02
    A = np.eye(2) + dt * np.array([[0.0, 1.0], [-25.0, -1.5]])
    B = np.array([[0.0], [dt]])
    C = np.zeros((2, 1, 1))
    D = np.zeros((1, 2, 1))
    if noisy:
        C[1, 0, 0] = 0.4 * dt           # 40 % signal-dependent noise
        D[0, 0, 0] = 0.2                # state-dependent sensory noise
    C0 = 0.01 * np.eye(2)
    H = np.array([[1.0, 0.0]])
    D0 = 0.05 * np.eye(1)
    E0 = (0.003 if noisy else 0.0) * np.eye(2)
    Q = np.zeros((2, 2, T))
    Q[:, :, :] = 1e-3 * np.eye(2)[:, :, None]
    Q[0, 0, -1] += 20.0
    R = 1e-4 * np.eye(1)
    X1 = np.array([0.4, 0.0])
    S1 = 1e-3 * np.eye(2)
    return A, B, C, C0, H, D, D0, E0, Q, R, X1, S1


def test_without_multiplicative_noise_it_is_lqr_and_the_kalman_filter():
    A, B, C, C0, H, D, D0, E0, Q, R, X1, S1 = _plant(noisy=False)
    r = wristlab.kalman_lqg(A, B, C * 0, C0, H, D * 0, D0, E0, Q, R, X1, S1)
    T = Q.shape[2]
    assert r["K"].shape == (T - 1, 2, 1) and r["L"].shape == (T - 1, 1, 2) and r["converged"]
    S = Q[:, :, -1]
    for t in range(T - 2, -1, -1):
        L = np.linalg.solve(R + B.T @ S @ B, B.T @ S @ A)
        np.testing.assert_allclose(r["L"][t], L, rtol=1e-10, atol=1e-10)  # rounding of two forms
        Acl = A - B @ L
        S = Q[:, :, t] + L.T @ R @ L + Acl.T @ S @ Acl
    P = S1.copy()
    for t in range(T - 1):
        Kf = P @ H.T @ np.linalg.inv(H @ P @ H.T + D0 @ D0.T)
        np.testing.assert_allclose(r["K"][t], A @ Kf, rtol=1e-10, atol=1e-10)
        P = A @ (np.eye(2) - Kf @ H) @ P @ A.T + C0 @ C0.T


def test_expected_cost_is_the_monte_carlo_cost_and_threads_do_not_matter():
    args = _plant()
    r = wristlab.kalman_lqg(*args, simulate=3000, seed=11)
    assert r["x"].shape == (3000, 30, 2) and r["u"].shape == (3000, 29, 1)
    # Three standard errors (a fixed seed: deterministic).
    assert abs(r["simulated_cost"] - r["cost"]) <= 3 * r["simulated_cost_se"]
    two = wristlab.kalman_lqg(*args, simulate=3000, seed=11, threads=2)
    np.testing.assert_array_equal(r["x"], two["x"])


def test_iteration_does_not_increase_the_cost_without_internal_noise():
    A, B, C, C0, H, D, D0, E0, Q, R, X1, S1 = _plant()
    r = wristlab.kalman_lqg(A, B, C, C0, H, D, D0, 0 * E0, Q, R, X1, S1)
    h = r["cost_history"]
    assert len(h) >= 3 and np.all(np.diff(h) <= 1e-12 * h[:-1])
    flagged = wristlab.kalman_lqg(A, B, C, C0, H, D, D0, E0, Q, R, X1, S1, max_iterations=1)
    assert flagged["iterations"] == 1 and not flagged["converged"]


@pytest.mark.parametrize("index,value,message", [
    (0, np.zeros((2, 3)), "A must be square"),
    (1, np.zeros((3, 1)), "B must be"),
    (9, -np.eye(1), "R must be positive definite"),
    (11, -np.eye(2), "S1 must be positive semidefinite"),
    (8, np.zeros((2, 2)), "Q must be a 3-D array"),
    (6, np.zeros((2, 2)), "D0 must be 1 x 1"),
    (10, np.zeros(3), "X1 must have"),
    (2, np.zeros((2, 2, 1)), r"C\[:, :, 0\] must be 2 x 1"),
])
def test_bad_arguments_are_value_errors_naming_them(index, value, message):
    args = list(_plant())
    args[index] = value
    with pytest.raises(ValueError, match=message):
        wristlab.kalman_lqg(*args)


def _double_integrator(dt=0.01):
    return np.array([[1.0, dt], [0.0, 1.0]]), np.array([[0.0], [dt]])


def test_minimum_variance_meets_its_constraints_and_has_a_bell_shaped_velocity():
    A, B = _double_integrator()
    T, hold = 61, 11
    r = wristlab.minimum_variance(A, B, 0.5, [0.0, 0.0], [1.0, 0.0], T, hold)
    assert r["u"].shape == (T - 1, 1) and r["mean"].shape == (T, 2) and r["covariance"].shape == (T, 2, 2)
    np.testing.assert_allclose(r["mean"][T - hold:], np.tile([1.0, 0.0], (hold, 1)), atol=1e-10)
    v = r["mean"][: T - hold + 1, 1]
    assert 0.4 <= np.argmax(v) / (len(v) - 1) <= 0.6
    assert np.corrcoef(v, v[::-1])[0, 1] >= 0.9
    # The covariance is the forward propagation of the noise of the commands.
    cov = np.zeros((2, 2))
    for t in range(T - 1):
        cov = A @ cov @ A.T + 0.5 * r["u"][t, 0] ** 2 * B @ B.T
    np.testing.assert_allclose(r["covariance"][-1], cov, rtol=1e-12)


def test_minimum_variance_refuses_bad_arguments():
    A, B = _double_integrator()
    with pytest.raises(ValueError, match="k must be finite and > 0"):
        wristlab.minimum_variance(A, B, 0.0, [0, 0], [1, 0], 31, 5)
    with pytest.raises(ValueError, match=r"hold must be in \[1, T-1\]"):
        wristlab.minimum_variance(A, B, 1.0, [0, 0], [1, 0], 31, 40)
    with pytest.raises(ValueError, match="x_goal must have"):
        wristlab.minimum_variance(A, B, 1.0, [0, 0], [1, 0, 0], 31, 5)
    with pytest.raises(ValueError, match="P must be"):
        wristlab.minimum_variance(A, B, 1.0, [0, 0], [1, 0], 31, 5, P=np.eye(3))


def _varying(T=30, noisy=True):
    """The oscillator with a stiffness that grows and an input gain that turns over the horizon:
    A (T-1, 2, 2), B (T-1, 2, 1) and, noisy, C (T-1, 2, 1, 1)."""
    A0, B0, C0_, C0, H, D, D0, E0, Q, R, X1, S1 = _plant(T, noisy)
    dt = 0.02
    s = np.linspace(0.0, 1.0, T - 1)
    A = np.stack([np.eye(2) + dt * np.array([[0.0, 1.0], [-25.0 - 20.0 * si, -1.5]]) for si in s])
    B = np.stack([np.array([[0.0], [dt * (1.0 + si)]]) for si in s])
    C = np.zeros((T - 1, 2, 1, 1))
    if noisy:
        C[:, :, :, 0] = 0.4 * B
    return A, B, C, C0, H, D, D0, E0, Q, R, X1, S1


def test_time_varying_without_multiplicative_noise_is_time_varying_lqr_and_kalman_filter():
    A, B, C, C0, H, D, D0, E0, Q, R, X1, S1 = _varying(noisy=False)
    r = wristlab.kalman_lqg(A, B, C, C0, H, D, D0, E0, Q, R, X1, S1)
    T = Q.shape[2]
    S = Q[:, :, -1]
    for t in range(T - 2, -1, -1):
        L = np.linalg.solve(R + B[t].T @ S @ B[t], B[t].T @ S @ A[t])
        np.testing.assert_allclose(r["L"][t], L, rtol=1e-10, atol=1e-10)  # rounding of two forms
        Acl = A[t] - B[t] @ L
        S = Q[:, :, t] + L.T @ R @ L + Acl.T @ S @ Acl
    P = S1.copy()
    for t in range(T - 1):
        Kf = P @ H.T @ np.linalg.inv(H @ P @ H.T + D0 @ D0.T)
        np.testing.assert_allclose(r["K"][t], A[t] @ Kf, rtol=1e-10, atol=1e-10)
        P = A[t] @ (np.eye(2) - Kf @ H) @ P @ A[t].T + C0 @ C0.T


def test_time_varying_expected_cost_is_the_monte_carlo_cost():
    r = wristlab.kalman_lqg(*_varying(), simulate=3000, seed=5)
    # Three standard errors (a fixed seed: deterministic).
    assert abs(r["simulated_cost"] - r["cost"]) <= 3 * r["simulated_cost_se"]


def test_time_varying_with_constant_steps_is_the_time_invariant_call():
    A, B, C, C0, H, D, D0, E0, Q, R, X1, S1 = _plant()
    T = Q.shape[2]
    a = wristlab.kalman_lqg(A, B, C, C0, H, D, D0, E0, Q, R, X1, S1)
    b = wristlab.kalman_lqg(np.stack([A] * (T - 1)), B, C, C0, H, D, D0, E0, Q, R, X1, S1)
    np.testing.assert_array_equal(a["L"], b["L"])


@pytest.mark.parametrize("index,value,message", [
    (0, np.zeros((28, 2, 2)), "A must hold T-1 = 29"),
    (1, np.zeros((29, 3, 1)), r"B\[0\] must be nx x nu"),
    (2, np.zeros((29, 2, 2, 1)), r"C\[0\]\[0\] must be 2 x 1"),
    (0, np.zeros((2, 2, 2, 2)), "A must be a 2-D array"),
    (2, np.zeros((2, 2, 2, 2, 2)), "C must be a 3-D array"),
])
def test_time_varying_bad_arguments_are_value_errors_naming_them(index, value, message):
    args = list(_varying())
    args[index] = value
    with pytest.raises(ValueError, match=message):
        wristlab.kalman_lqg(*args)


def test_minimum_variance_on_time_varying_affine_dynamics_meets_its_constraints():
    """A double integrator whose input gain grows and which drifts (c_t): the plan's mean, propagated
    here in NumPy, holds the goal over the hold to 1e-10, and the covariance is the forward one."""
    dt, T, hold = 0.01, 41, 6
    s = np.linspace(0.0, 1.0, T - 1)
    A = np.stack([np.array([[1.0, dt], [0.0, 1.0 - 0.2 * dt * si]]) for si in s])
    B = np.stack([np.array([[0.0], [dt * (1.0 + si)]]) for si in s])
    c = np.stack([np.array([0.0, 0.05 * dt * si]) for si in s])
    goal = np.array([1.0, 0.0])
    r = wristlab.minimum_variance(A, B, 0.5, [0.0, 0.0], goal, T, hold, P=np.array([[1.0, 0.0]]), c=c)
    x = np.zeros(2)
    cov = np.zeros((2, 2))
    for t in range(T - 1):
        x = A[t] @ x + B[t] @ r["u"][t] + c[t]
        cov = A[t] @ cov @ A[t].T + 0.5 * r["u"][t, 0] ** 2 * B[t] @ B[t].T
        if t + 1 >= T - hold:
            assert abs(x[0] - 1.0) < 1e-10
    np.testing.assert_allclose(r["mean"][-1], x, atol=1e-12)
    np.testing.assert_allclose(r["covariance"][-1], cov, rtol=1e-12)
    with pytest.raises(ValueError, match=r"c\[0\] must have nx = 2"):
        wristlab.minimum_variance(A, B, 0.5, [0.0, 0.0], goal, T, hold, c=np.zeros((T - 1, 3)))
