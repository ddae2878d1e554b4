// Inverse and forward dynamics, the mass matrix, minimum-jerk movements and forward simulation
// on NumPy arrays of joint states. The loops over states run without the GIL.
#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/movement_simulation.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab::python {
namespace {

void require_same_shape(const std::vector<const JointArray*>& arrays, const char* names) {
  for (const JointArray* a : arrays)
    if (a->rows() != arrays[0]->rows() || a->single() != arrays[0]->single())
      throw InputError(std::string(names) + " must have the same shape");
}

void store(double* out, std::size_t i, const Eigen::Vector3d& v) {
  out[3 * i] = v[0];
  out[3 * i + 1] = v[1];
  out[3 * i + 2] = v[2];
}

py::dict inverse_dynamics_arrays(const py::object& params, const py::handle& q_in, const py::handle& qd_in,
                                 const py::handle& qdd_in, const std::string& approximation) {
  const DynamicsModel model(parameters_argument(params));
  const Approximation a = approximation_from_string(approximation);
  const JointArray q(q_in, "q"), qd(qd_in, "qd"), qdd(qdd_in, "qdd");
  require_same_shape({&q, &qd, &qdd}, "q, qd and qdd");
  const std::size_t n = q.rows();
  const char* names[6] = {"acceleration", "velocity_product", "damping", "stiffness", "gravity", "total"};
  py::array_t<double> out[6];
  double* d[6];
  for (int k = 0; k < 6; ++k) {
    out[k] = joint_output(n, q.single());
    d[k] = out[k].mutable_data();
  }
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < n; ++i) {
      const TorqueComponents t = inverse_dynamics(model, q.row(i), qd.row(i), qdd.row(i), a);
      store(d[0], i, t.acceleration);
      store(d[1], i, t.velocity_product);
      store(d[2], i, t.damping);
      store(d[3], i, t.stiffness);
      store(d[4], i, t.gravity);
      store(d[5], i, t.total);
    }
  }
  py::dict result;
  for (int k = 0; k < 6; ++k) result[names[k]] = out[k];
  return result;
}

py::array_t<double> forward_acceleration_array(const py::object& params, const py::handle& q_in,
                                               const py::handle& qd_in, const py::handle& tau_in) {
  const DynamicsModel model(parameters_argument(params));
  const JointArray q(q_in, "q"), qd(qd_in, "qd"), tau(tau_in, "tau");
  require_same_shape({&q, &qd, &tau}, "q, qd and tau");
  py::array_t<double> out = joint_output(q.rows(), q.single());
  double* d = out.mutable_data();
  py::gil_scoped_release nogil;
  for (std::size_t i = 0; i < q.rows(); ++i) store(d, i, forward_acceleration(model, q.row(i), qd.row(i), tau.row(i)));
  return out;
}

// A (3, 3) array for one state, (N, 3, 3) for N.
py::array_t<double> matrix_output(const JointArray& q) {
  const auto n = static_cast<py::ssize_t>(q.rows());
  return q.single() ? py::array_t<double>({py::ssize_t{3}, py::ssize_t{3}})
                    : py::array_t<double>({n, py::ssize_t{3}, py::ssize_t{3}});
}

void store(double* out, std::size_t i, const Eigen::Matrix3d& A) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[9 * i + 3 * static_cast<std::size_t>(r) + static_cast<std::size_t>(c)] = A(r, c);
}

py::array_t<double> mass_matrix_array(const py::object& params, const py::handle& q_in,
                                      const std::string& approximation) {
  const DynamicsModel model(parameters_argument(params));
  const Approximation a = approximation_from_string(approximation);
  const JointArray q(q_in, "q");
  py::array_t<double> out = matrix_output(q);
  double* d = out.mutable_data();
  py::gil_scoped_release nogil;
  for (std::size_t i = 0; i < q.rows(); ++i) store(d, i, mass_matrix(model, q.row(i), a));
  return out;
}

py::dict stiffness_arrays(const py::object& params, const py::handle& q_in) {
  const DynamicsModel model(parameters_argument(params));
  const JointArray q(q_in, "q");
  py::array_t<double> torque = joint_output(q.rows(), q.single()), stiffness = matrix_output(q);
  py::array_t<double> energy = q.single() ? py::array_t<double>(std::vector<py::ssize_t>{})
                                          : py::array_t<double>(static_cast<py::ssize_t>(q.rows()));
  double *t = torque.mutable_data(), *k = stiffness.mutable_data(), *e = energy.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < q.rows(); ++i) {
      store(t, i, stiffness_torque(model, q.row(i)));
      store(k, i, stiffness_matrix(model, q.row(i)));
      e[i] = elastic_potential(model, q.row(i));
    }
  }
  py::dict result;
  result["torque"] = torque;
  result["stiffness"] = stiffness;
  result["energy"] = q.single() ? py::object(py::float_(e[0])) : py::object(energy);
  return result;
}

// Times as a checked 1-D float64 array.
std::vector<double> times_argument(const py::handle& times, const char* name) {
  const py::array given = py::module_::import("numpy").attr("asarray")(times);
  const char kind = given.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(std::string(name) + ": expected real numbers, got dtype " + py::str(given.dtype()).cast<std::string>());
  if (given.ndim() > 1) throw InputError(std::string(name) + ": expected a number or a 1-D array of times [s]");
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(given);
  std::vector<double> t(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i])) throw InputError(std::string(name) + "[" + std::to_string(i) + "] is not finite");
  return t;
}

py::tuple minimum_jerk_arrays(const py::handle& start, const py::handle& end, double duration, const py::handle& times) {
  const MinimumJerkMovement plan(joint_vector(start, "start"), joint_vector(end, "end"), duration);
  const std::vector<double> t = times_argument(times, "times");
  const bool single = py::module_::import("numpy").attr("ndim")(times).cast<int>() == 0;
  py::array_t<double> q = joint_output(t.size(), single), qd = joint_output(t.size(), single),
                      qdd = joint_output(t.size(), single);
  double *dq = q.mutable_data(), *dqd = qd.mutable_data(), *dqdd = qdd.mutable_data();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const JointSample s = plan.sample(t[i]);
    store(dq, i, s.q);
    store(dqd, i, s.qd);
    store(dqdd, i, s.qdd);
  }
  return py::make_tuple(q, qd, qdd);
}

py::array_t<double> joint_rows(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> out = joint_output(v.size(), false);
  double* d = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) store(d, i, v[i]);
  return out;
}

py::tuple simulate_arrays(const py::object& params, const py::handle& start_deg, const py::object& end_deg,
                          double duration, double settle, const py::object& torques, double dt, double rtol,
                          double atol) {
  const Parameters p = parameters_argument(params);
  const Eigen::Vector3d q0 = joint_vector(start_deg, "start_deg") * kDeg;
  if (end_deg.is_none() == torques.is_none())
    throw InputError("simulate: give either end_deg (a planned movement) or torques");
  MovementSimulationOptions o;
  o.settle_s = settle;
  o.output_dt = dt;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = atol;
  SimulatedMovement m;
  if (!end_deg.is_none()) {
    const Eigen::Vector3d q1 = joint_vector(end_deg, "end_deg") * kDeg;
    py::gil_scoped_release nogil;
    m = simulate_planned_movement(p, q0, q1, duration, o);
  } else {
    const py::array given = py::module_::import("numpy").attr("asarray")(torques);
    if (given.ndim() != 2 || given.shape(1) != 4)
      throw InputError("torques: expected shape (N, 4): time [s], tau_alpha, tau_beta, tau_gamma [N m]");
    const py::array tau = given[py::make_tuple(py::slice(0, given.shape(0), 1), py::slice(1, 4, 1))];
    const JointArray values(tau, "torques[:, 1:]");
    TorqueSeries series;
    series.t = times_argument(given[py::make_tuple(py::slice(0, given.shape(0), 1), 0)], "torques[:, 0]");
    for (std::size_t i = 0; i < values.rows(); ++i) series.tau.push_back(values.row(i));
    py::gil_scoped_release nogil;
    m = simulate_torque_series(p, q0, series, o);
  }
  return py::make_tuple(py::array_t<double>(static_cast<py::ssize_t>(m.t.size()), m.t.data()), joint_rows(m.q),
                        joint_rows(m.qd), joint_rows(m.qdd), joint_rows(m.tau));
}

}  // namespace

void bind_dynamics(py::module_& m) {
  m.def("inverse_dynamics", &inverse_dynamics_arrays, py::arg("params"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
        py::arg("approximation") = "full",
        R"(Inverse dynamics, Eq. 2-2: the active joint torque for each state, split by the element
that demands it.

params: Parameters, or a preset name or parameter file. q [rad], qd [rad/s], qdd [rad/s^2]:
arrays of shape (3,) for one state or (N, 3), columns (alpha, beta, gamma) = (PS, FE, RUD).
approximation: "full", "no-velocity", "linearized" or "decoupled" (Section 2.3.3).
Returns a dict of arrays of q's shape [N m]: acceleration (M qdd), velocity_product (G, H, I),
damping (B qd), stiffness (tau_K(q): K q, or with stiffness limits the large-angle stiffness
torque, stiffness()["torque"]), gravity and total. The numbers are those of
`wristlab inverse-dynamics`.)");
  m.def("forward_acceleration", &forward_acceleration_array, py::arg("params"), py::arg("q"), py::arg("qd"),
        py::arg("tau"),
        R"(Forward dynamics of the full model: qdd = M^-1 (tau - c - B qd - tau_K - g) [rad/s^2] for
states q [rad], qd [rad/s] and torques tau [N m] of shape (3,) or (N, 3).)");
  m.def("mass_matrix", &mass_matrix_array, py::arg("params"), py::arg("q"), py::arg("approximation") = "full",
        R"(The mass matrix M(q) [kg m^2] (Table 2-1's A..F): shape (3, 3) for q of shape (3,) [rad],
(N, 3, 3) for (N, 3).)");
  m.def("stiffness", &stiffness_arrays, py::arg("params"), py::arg("q"),
        R"(The joint's elastic stiffness at postures q [rad] of shape (3,) or (N, 3): a dict of
torque (tau_K(q) = dV_el/dq [N m], q's shape), stiffness (K(q) = d tau_K/dq [N m/rad], (3, 3)
or (N, 3, 3)) and energy (V_el(q) [J], a float or shape (N,)). Without stiffness limits
tau_K = K q, K(q) = K and V_el = q^T K q / 2 (K with an orthosis's K_o); with a
[stiffness_limits] table the large-angle stiffness of docs/model.md.)");
  m.def("minimum_jerk", &minimum_jerk_arrays, py::arg("start"), py::arg("end"), py::arg("duration"), py::arg("times"),
        R"(The minimum-jerk movement from posture start to end [rad] over duration [s] (Section 3.2.2),
at rest before 0 and after duration, sampled at times [s] (a number or a 1-D array).
Returns (q [rad], qd [rad/s], qdd [rad/s^2]), each of shape (3,) or (len(times), 3).)");
  m.def("simulate", &simulate_arrays, py::arg("params"), py::arg("start_deg") = std::vector<double>{0.0, 0.0, 0.0},
        py::arg("end_deg") = py::none(), py::arg("duration") = 0.5, py::arg("settle") = 1.0,
        py::arg("torques") = py::none(), py::arg("dt") = 1e-3, py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10,
        R"(Forward simulation with SUNDIALS CVODE, as `wristlab simulate`: from rest at start_deg
(alpha, beta, gamma) [deg], either the inverse-dynamics torques of the minimum-jerk movement
to end_deg [deg] over duration [s], or torques, an (N, 4) array of time [s] and tau_alpha,
tau_beta, tau_gamma [N m] (linear in between, held after the end); simulated until settle [s]
after the movement or the last torque. dt: sample spacing [s]; rtol, atol: CVODE tolerances.
Returns (t [s], q [rad], qd [rad/s], qdd [rad/s^2], tau [N m]), arrays of N samples.)");
}

}  // namespace wristlab::python
