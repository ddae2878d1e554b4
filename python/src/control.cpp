// The linear-system solvers of stochastic optimal control (numerics/kalman_lqg.hpp,
// numerics/minimum_variance.hpp) on NumPy arrays, in the argument order and shapes of Todorov's
// published kalman_lqg code (3-D arrays with the matrix index last).
#include "bindings.hpp"

#include <array>
#include <optional>
#include <string>

#include "wristlab/common/error.hpp"
#include "wristlab/numerics/kalman_lqg.hpp"
#include "wristlab/numerics/minimum_variance.hpp"

namespace wristlab::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array real_array(const py::handle& value, const char* fn, const char* name) {
  const py::object np = py::module_::import("numpy");
  const py::object a = np.attr("asarray")(value);
  const std::string kind = py::str(a.attr("dtype").attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u")
    throw InputError(std::string(fn) + ": " + name + " must be an array of real numbers (dtype kind '" + kind + "')");
  return Array::ensure(a);
}

Eigen::MatrixXd matrix_argument(const py::handle& value, const char* fn, const char* name) {
  const Array a = real_array(value, fn, name);
  if (a.ndim() != 2)
    throw InputError(std::string(fn) + ": " + name + " must be a 2-D array, got " + std::to_string(a.ndim()) + " dimensions");
  Eigen::MatrixXd M(a.shape(0), a.shape(1));
  auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) M(i, j) = v(i, j);
  return M;
}

Eigen::VectorXd vector_argument(const py::handle& value, const char* fn, const char* name) {
  const Array a = real_array(value, fn, name);
  if (a.ndim() != 1)
    throw InputError(std::string(fn) + ": " + name + " must be a 1-D array, got " + std::to_string(a.ndim()) + " dimensions");
  Eigen::VectorXd x(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) x[i] = a.data()[i];
  return x;
}

// The matrices of a 3-D array taken along `axis` (0: shape (n, r, c); 2: shape (r, c, n)).
std::vector<Eigen::MatrixXd> matrices_along(const Array& a, int axis) {
  const int rows = axis == 0 ? 1 : 0, cols = axis == 2 ? 1 : 2;
  std::vector<Eigen::MatrixXd> out(static_cast<std::size_t>(a.shape(axis)), Eigen::MatrixXd(a.shape(rows), a.shape(cols)));
  auto v = a.unchecked<3>();
  std::array<py::ssize_t, 3> at{};
  for (at[axis] = 0; at[axis] < a.shape(axis); ++at[axis])
    for (at[rows] = 0; at[rows] < a.shape(rows); ++at[rows])
      for (at[cols] = 0; at[cols] < a.shape(cols); ++at[cols])
        out[static_cast<std::size_t>(at[axis])](at[rows], at[cols]) = v(at[0], at[1], at[2]);
  return out;
}

// A stack of matrices, the matrix index last: shape (r, c, n); a 2-D (r, c) is one matrix.
std::vector<Eigen::MatrixXd> stack_argument(const py::handle& value, const char* fn, const char* name) {
  const Array a = real_array(value, fn, name);
  if (a.ndim() == 2) return {matrix_argument(value, fn, name)};
  if (a.ndim() != 3)
    throw InputError(std::string(fn) + ": " + name + " must be a 3-D array (rows, columns, count), got " +
                     std::to_string(a.ndim()) + " dimensions");
  return matrices_along(a, 2);
}

// Matrices of one size as an array (count, rows, cols).
py::array_t<double> stacked(const std::vector<Eigen::MatrixXd>& ms, Eigen::Index rows, Eigen::Index cols) {
  py::array_t<double> out({static_cast<py::ssize_t>(ms.size()), static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto o = out.mutable_unchecked<3>();
  for (std::size_t k = 0; k < ms.size(); ++k)
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) o(static_cast<py::ssize_t>(k), i, j) = ms[k](i, j);
  return out;
}

// Column t of M (rows x T) as row t: an array (T, rows).
py::array_t<double> time_rows(const Eigen::MatrixXd& M) {
  py::array_t<double> out({static_cast<py::ssize_t>(M.cols()), static_cast<py::ssize_t>(M.rows())});
  auto o = out.mutable_unchecked<2>();
  for (Eigen::Index t = 0; t < M.cols(); ++t)
    for (Eigen::Index i = 0; i < M.rows(); ++i) o(t, i) = M(i, t);
  return out;
}

// Trials of (rows x T) matrices as an array (trials, T, rows).
py::array_t<double> trial_rows(const std::vector<Eigen::MatrixXd>& trials) {
  const Eigen::Index rows = trials.empty() ? 0 : trials[0].rows(), T = trials.empty() ? 0 : trials[0].cols();
  py::array_t<double> out({static_cast<py::ssize_t>(trials.size()), static_cast<py::ssize_t>(T), static_cast<py::ssize_t>(rows)});
  auto o = out.mutable_unchecked<3>();
  for (std::size_t n = 0; n < trials.size(); ++n)
    for (Eigen::Index t = 0; t < T; ++t)
      for (Eigen::Index i = 0; i < rows; ++i) o(static_cast<py::ssize_t>(n), t, i) = trials[n](i, t);
  return out;
}

// A plant matrix (A or B), 2-D (r, c) or per step 3-D (T-1, r, c); `shape` names r and c.
Array plant_array(const py::handle& value, const char* fn, const char* name, const char* shape) {
  const Array a = real_array(value, fn, name);
  if (a.ndim() != 2 && a.ndim() != 3)
    throw InputError(std::string(fn) + ": " + name + " must be a 2-D array (" + shape + ") or a 3-D array (T-1, " + shape +
                     "), got " + std::to_string(a.ndim()) + " dimensions");
  return a;
}

// A plant matrix per step: the 3-D array's, the time index first, or the 2-D one repeated.
std::vector<Eigen::MatrixXd> per_step(const Array& a, const py::handle& value, const char* fn, const char* name,
                                      std::size_t steps) {
  return a.ndim() == 3 ? matrices_along(a, 0) : std::vector<Eigen::MatrixXd>(steps, matrix_argument(value, fn, name));
}

// The control-noise matrices per step: shape (steps, nx, nu, nc), the step first and the noise
// index last.
std::vector<std::vector<Eigen::MatrixXd>> noise_steps_argument(const Array& a) {
  std::vector<std::vector<Eigen::MatrixXd>> out(static_cast<std::size_t>(a.shape(0)));
  auto v = a.unchecked<4>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    auto& ck = out[static_cast<std::size_t>(k)];
    ck.assign(static_cast<std::size_t>(a.shape(3)), Eigen::MatrixXd(a.shape(1), a.shape(2)));
    for (py::ssize_t n = 0; n < a.shape(3); ++n)
      for (py::ssize_t i = 0; i < a.shape(1); ++i)
        for (py::ssize_t j = 0; j < a.shape(2); ++j) ck[static_cast<std::size_t>(n)](i, j) = v(k, i, j, n);
  }
  return out;
}

py::dict kalman_lqg_dict(const py::handle& A, const py::handle& B, const py::handle& C, const py::handle& C0,
                         const py::handle& H, const py::handle& D, const py::handle& D0, const py::handle& E0,
                         const py::handle& Q, const py::handle& R, const py::handle& X1, const py::handle& S1,
                         int simulate, long long seed, double tolerance, int max_iterations, int threads) {
  const char* fn = "kalman_lqg";
  // A, B (2-D) and C (3-D) time-invariant, or A, B (3-D) and C (4-D) with the step first: the
  // time-varying problem, used when any of the three varies.
  const Array a_array = plant_array(A, fn, "A", "nx, nx"), b_array = plant_array(B, fn, "B", "nx, nu");
  const Array c_array = real_array(C, fn, "C");
  if (c_array.ndim() < 2 || c_array.ndim() > 4)
    throw InputError(std::string(fn) + ": C must be a 3-D array (nx, nu, nc) or a 4-D array (T-1, nx, nu, nc), got " +
                     std::to_string(c_array.ndim()) + " dimensions");
  const bool varying = a_array.ndim() == 3 || b_array.ndim() == 3 || c_array.ndim() == 4;
  std::vector<Eigen::MatrixXd> a_steps, b_steps;
  std::vector<std::vector<Eigen::MatrixXd>> c_steps;
  Eigen::MatrixXd a, b;
  std::vector<Eigen::MatrixXd> c;
  const std::vector<Eigen::MatrixXd> d = stack_argument(D, fn, "D");
  const Eigen::MatrixXd c0 = matrix_argument(C0, fn, "C0"), h = matrix_argument(H, fn, "H");
  const Eigen::MatrixXd d0 = matrix_argument(D0, fn, "D0"), e0 = matrix_argument(E0, fn, "E0");
  const Array q_array = real_array(Q, fn, "Q");
  if (q_array.ndim() != 3)
    throw InputError(std::string(fn) + ": Q must be a 3-D array (nx, nx, T), got " + std::to_string(q_array.ndim()) + " dimensions");
  const std::vector<Eigen::MatrixXd> q = stack_argument(Q, fn, "Q");
  const Eigen::MatrixXd r = matrix_argument(R, fn, "R"), s1 = matrix_argument(S1, fn, "S1");
  const Eigen::VectorXd x1 = vector_argument(X1, fn, "X1");
  if (seed < 0) throw InputError("kalman_lqg: seed must be >= 0, got " + std::to_string(seed));
  KalmanLqgOptions o;
  o.simulate = simulate;
  o.seed = static_cast<std::uint64_t>(seed);
  o.tolerance = tolerance;
  o.max_iterations = max_iterations;
  o.threads = threads;
  const auto steps = static_cast<std::size_t>(q.size() > 0 ? q.size() - 1 : 0);
  if (varying) {
    a_steps = per_step(a_array, A, fn, "A", steps);
    b_steps = per_step(b_array, B, fn, "B", steps);
    if (c_array.ndim() == 4) {
      c_steps = noise_steps_argument(c_array);
    } else {
      const std::vector<Eigen::MatrixXd> c_one = stack_argument(C, fn, "C");
      if (!c_one.empty() && c_one[0].size() > 0) c_steps.assign(steps, c_one);
    }
    // An empty control noise (nc = 0) in any step is no control noise.
    if (!c_steps.empty() && c_steps[0].empty()) c_steps.clear();
  } else {
    a = matrix_argument(A, fn, "A");
    b = matrix_argument(B, fn, "B");
    c = stack_argument(C, fn, "C");
  }
  const Eigen::Index nx = varying ? (a_steps.empty() ? 0 : a_steps[0].rows()) : a.rows();
  const Eigen::Index nu = varying ? (b_steps.empty() ? 0 : b_steps[0].cols()) : b.cols();
  KalmanLqgResult res;
  {
    py::gil_scoped_release nogil;
    res = varying ? kalman_lqg(a_steps, b_steps, c_steps, c0, h, d, d0, e0, q, r, x1, s1, o)
                  : kalman_lqg(a, b, c, c0, h, d, d0, e0, q, r, x1, s1, o);
  }
  py::dict out;
  out["K"] = stacked(res.K, nx, h.rows());
  out["L"] = stacked(res.L, nu, nx);
  out["cost"] = res.cost;
  out["iterations"] = res.iterations;
  out["converged"] = res.converged;
  out["cost_history"] = py::array_t<double>(static_cast<py::ssize_t>(res.cost_history.size()), res.cost_history.data());
  out["mean"] = time_rows(res.mean);
  if (simulate > 0) {
    out["simulated_cost"] = res.simulated_cost;
    out["simulated_cost_se"] = res.simulated_cost_se;
    out["x"] = trial_rows(res.x);
    out["u"] = trial_rows(res.u);
  }
  return out;
}

py::dict minimum_variance_dict(const py::handle& A, const py::handle& B, double k, const py::handle& x0,
                               const py::handle& x_goal, int T, int hold, const py::object& P, const py::object& c) {
  const char* fn = "minimum_variance";
  // A (nx, nx) and B (nx, nu), or per step A (T-1, nx, nx), B (T-1, nx, nu) and the affine term
  // c (T-1, nx): the time-varying call when any of them is given per step.
  const Array a_array = plant_array(A, fn, "A", "nx, nx"), b_array = plant_array(B, fn, "B", "nx, nu");
  const bool varying = a_array.ndim() == 3 || b_array.ndim() == 3 || !c.is_none();
  const Eigen::VectorXd x = vector_argument(x0, fn, "x0"), g = vector_argument(x_goal, fn, "x_goal");
  std::optional<Eigen::MatrixXd> p;
  if (!P.is_none()) p = matrix_argument(P, fn, "P");
  MinimumVarianceResult r;
  if (varying) {
    if (T < 2) throw InputError(std::string(fn) + ": T must be >= 2 (time points x_1..x_T), got " + std::to_string(T));
    const auto steps = static_cast<std::size_t>(T - 1);
    const std::vector<Eigen::MatrixXd> a = per_step(a_array, A, fn, "A", steps), b = per_step(b_array, B, fn, "B", steps);
    std::vector<Eigen::VectorXd> offsets;
    if (!c.is_none()) {
      const Eigen::MatrixXd cm = matrix_argument(c, fn, "c");  // (T-1, nx): row t is c_{t+1}
      for (Eigen::Index t = 0; t < cm.rows(); ++t) offsets.push_back(cm.row(t).transpose());
    }
    r = minimum_variance(a, b, offsets, k, x, g, T, hold, p);
  } else {
    r = minimum_variance(matrix_argument(A, fn, "A"), matrix_argument(B, fn, "B"), k, x, g, T, hold, p);
  }
  py::dict out;
  out["u"] = time_rows(r.u);
  out["mean"] = time_rows(r.mean);
  out["covariance"] = stacked(r.covariance, x.size(), x.size());
  out["objective"] = r.objective;
  out["constraint_residual"] = r.constraint_residual;
  return out;
}

}  // namespace

void bind_control(py::module_& m) {
  m.def("kalman_lqg", &kalman_lqg_dict, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("C0"), py::arg("H"),
        py::arg("D"), py::arg("D0"), py::arg("E0"), py::arg("Q"), py::arg("R"), py::arg("X1"), py::arg("S1"),
        py::arg("simulate") = 0, py::arg("seed") = 1, py::arg("tolerance") = 1e-14, py::arg("max_iterations") = 500,
        py::arg("threads") = 1,
        "Todorov's (2005) iterative optimal controller and filter for a linear system with control-dependent,\n"
        "state-dependent, additive and internal noise (docs/python.md). Shapes: A (nx, nx), B (nx, nu),\n"
        "C (nx, nu, nc), or time-varying A (T-1, nx, nx), B (T-1, nx, nu), C (T-1, nx, nu, nc) (step first),\n"
        "C0 (nx, nx), H (ny, nx), D (ny, nx, nd), D0 (ny, ny), E0 (nx, nx), Q (nx, nx, T),\n"
        "R (nu, nu), X1 (nx,), S1 (nx, nx); control noise enters as C[:, :, i] u (Todorov's code: B C_i u).\n"
        "Returns a dict: K (T-1, nx, ny), L (T-1, nu, nx), cost, iterations, converged, cost_history,\n"
        "mean (T, nx), and with simulate > 0 simulated_cost, simulated_cost_se, x (simulate, T, nx),\n"
        "u (simulate, T-1, nu).");
  m.def("minimum_variance", &minimum_variance_dict, py::arg("A"), py::arg("B"), py::arg("k"), py::arg("x0"),
        py::arg("x_goal"), py::arg("T"), py::arg("hold"), py::arg("P") = py::none(), py::arg("c") = py::none(),
        "Harris & Wolpert's (1998) minimum-variance plan: the commands u_1..u_{T-1} of\n"
        "x_{t+1} = A x_t + B (u_t + w_t), Var w_{t,j} = k u_{t,j}^2, that minimise the summed variance of P x_t\n"
        "over the last `hold` points with P E[x_t] = P x_goal there (P = None: the identity). Time-varying\n"
        "affine dynamics x_{t+1} = A_t x_t + B_t (u_t + w_t) + c_t: A (T-1, nx, nx), B (T-1, nx, nu), c (T-1, nx).\n"
        "Returns a dict:\n"
        "u (T-1, nu), mean (T, nx), covariance (T, nx, nx), objective, constraint_residual.");
}

}  // namespace wristlab::python
