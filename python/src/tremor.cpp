// The model at rest: modes, frequency response and tremor simulation (docs/tremor.md), as the
// modes, frequency-response and tremor commands compute them.
#include "bindings.hpp"

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/modes.hpp"
#include "wristlab/model/static_stability.hpp"
#include "wristlab/model/tremor.hpp"

namespace wristlab::python {
namespace {

Eigen::Vector3d rest_posture(const py::handle& posture_deg) {
  return joint_vector(posture_deg, "posture_deg") * kDeg;
}

// A RuntimeWarning (an exception when warnings are errors).
void runtime_warning(const std::string& message) {
  if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) throw py::error_already_set();
}

// The stability of the rest: a ValueError naming the eigenvalue and the posture when it is not
// stable, unless allow_unstable, and then a RuntimeWarning; as --allow-unstable of the commands.
StaticStability checked_rest(const LinearizedModel& lin, bool allow_unstable, const std::string& what) {
  const StaticStability s = static_stability(lin);
  if (s.stable()) return s;
  const std::string problem = describe_static_stability(s) + "; " + what + " about it describes no rest the wrist can hold";
  if (!allow_unstable) throw InputError(problem + " (allow_unstable=True computes it anyway)");
  runtime_warning(problem);
  return s;
}

void add_stability(py::dict& d, const StaticStability& s) {
  d["stable"] = s.stable();
  d["static_stiffness_min_nm_per_rad"] = s.min_stiffness_nm_per_rad;
  d["softest_direction"] = Eigen::Vector3d(s.softest_direction);
}

py::dict modes_dict(const py::object& params, const py::handle& posture_deg) {
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(parameters_argument(params)), rest_posture(posture_deg));
  const ModalAnalysis a = modal_analysis(lin);
  py::list kind;
  std::vector<double> fn, zeta, fd, fu;
  py::array_t<double> shapes({static_cast<py::ssize_t>(a.modes.size()), py::ssize_t{3}});
  auto s = shapes.mutable_unchecked<2>();
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    const Mode& m = a.modes[i];
    kind.append(std::string(to_string(m.kind)));
    fn.push_back(m.natural_frequency_hz);
    zeta.push_back(m.damping_ratio);
    fd.push_back(m.damped_frequency_hz);
    fu.push_back(m.undamped_frequency_hz);
    for (int j = 0; j < 3; ++j) s(static_cast<py::ssize_t>(i), j) = m.shape[j];
  }
  py::dict d;
  d["natural_frequency_hz"] = py::array_t<double>(static_cast<py::ssize_t>(fn.size()), fn.data());
  d["damping_ratio"] = py::array_t<double>(static_cast<py::ssize_t>(zeta.size()), zeta.data());
  d["damped_frequency_hz"] = py::array_t<double>(static_cast<py::ssize_t>(fd.size()), fd.data());
  d["undamped_frequency_hz"] = py::array_t<double>(static_cast<py::ssize_t>(fu.size()), fu.data());
  d["shape"] = shapes;
  d["kind"] = kind;
  d["damped_residual"] = a.damped_residual;
  d["undamped_residual"] = a.undamped_residual;
  add_stability(d, static_stability(lin));
  return d;
}

py::dict frequency_response_dict(const py::object& params, const py::handle& posture_deg,
                                 const py::object& frequencies_hz, bool allow_unstable) {
  const Parameters p = parameters_argument(params);
  const Eigen::Vector3d q0 = rest_posture(posture_deg);
  const py::array_t<double, py::array::c_style | py::array::forcecast> f =
      py::module_::import("numpy").attr("asarray")(frequencies_hz, "float64");
  if (f.ndim() != 1 || f.size() == 0) throw InputError("frequencies_hz: expected a non-empty 1-D array [Hz]");
  std::vector<double> freqs(f.data(), f.data() + f.size());
  for (double x : freqs)
    if (!std::isfinite(x) || !(x > 0.0)) throw InputError("frequencies_hz: every frequency must be finite and positive [Hz]");
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const StaticStability stability = checked_rest(lin, allow_unstable, "a frequency response");
  std::vector<FrequencyResponsePoint> r;
  {
    py::gil_scoped_release nogil;
    r = frequency_response(lin, freqs);
  }
  const auto n = static_cast<py::ssize_t>(r.size());
  py::array_t<std::complex<double>> H({n, py::ssize_t{3}, py::ssize_t{3}});
  py::array_t<double> pointing({n, py::ssize_t{3}});
  auto h = H.mutable_unchecked<3>();
  auto pt = pointing.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k)
    for (int i = 0; i < 3; ++i) {
      pt(k, i) = r[static_cast<std::size_t>(k)].pointing[i];
      for (int j = 0; j < 3; ++j) h(k, i, j) = r[static_cast<std::size_t>(k)].joint(i, j);
    }
  py::dict d;
  d["frequency_hz"] = py::array_t<double>(n, freqs.data());
  d["joint"] = H;
  d["pointing"] = pointing;
  add_stability(d, stability);
  return d;
}

py::dict tremor_dict(const py::object& params, const py::handle& posture_deg, const py::handle& amplitude_nm,
                     double frequency_hz, const py::object& band_hz, int components, unsigned long long seed,
                     double duration, double transient, double dt, bool allow_unstable) {
  const Parameters p = parameters_argument(params);
  const Eigen::Vector3d q0 = rest_posture(posture_deg);
  if (const std::string problem = validate_rest_posture(q0); !problem.empty()) throw InputError("posture_deg: " + problem);
  const StaticStability stability =
      checked_rest(linearize_at_rest(DynamicsModel(p), q0), allow_unstable, "a tremor steady state");
  TremorInput in;
  in.amplitude_nm = joint_vector(amplitude_nm, "amplitude_nm");
  in.frequency_hz = frequency_hz;
  if (!band_hz.is_none()) {
    const auto band = band_hz.cast<std::vector<double>>();
    if (band.size() != 2 || !(band[1] > band[0]))
      throw InputError("band_hz: expected (low, high) with low < high [Hz]");
    in.band_low_hz = band[0];
    in.band_high_hz = band[1];
  }
  in.components = components;
  in.seed = seed;
  TremorSimulation s;
  {
    py::gil_scoped_release nogil;
    s = simulate_tremor(p, q0, in, duration, transient, dt);
  }
  if (!s.steady_state) {
    const std::string problem = "not a steady state: " + steady_state_problem(s);
    if (!allow_unstable) throw InputError(problem + " (allow_unstable=True reports it anyway)");
    runtime_warning(problem);
  }
  py::dict d;
  d["t"] = py::array_t<double>(static_cast<py::ssize_t>(s.simulation.t.size()), s.simulation.t.data());
  py::array_t<double> q({static_cast<py::ssize_t>(s.simulation.q.size()), py::ssize_t{3}});
  auto qa = q.mutable_unchecked<2>();
  for (std::size_t k = 0; k < s.simulation.q.size(); ++k)
    for (int j = 0; j < 3; ++j) qa(static_cast<py::ssize_t>(k), j) = s.simulation.q[k][j];
  d["q"] = q;
  d["joint_peak"] = Eigen::Vector3d(s.steady.joint_peak);
  d["joint_rms"] = Eigen::Vector3d(s.steady.joint_rms);
  d["pointing_peak"] = s.steady.pointing_peak;
  d["pointing_rms"] = s.steady.pointing_rms;
  d["growth"] = s.growth;
  d["offset"] = s.offset;
  d["steady_state"] = s.steady_state;
  add_stability(d, stability);
  return d;
}

}  // namespace

void bind_tremor(py::module_& m) {
  m.def("modes", &modes_dict, py::arg("params"), py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0},
        R"(Modes of the model linearised at rest at posture_deg (alpha, beta, gamma) [deg], as
`wristlab modes`: a dict of arrays, one entry per mode sorted by natural frequency:
natural_frequency_hz, damping_ratio, damped_frequency_hz, undamped_frequency_hz, shape
((modes, 3), M-normalised [1/sqrt(kg m^2)]), kind ("underdamped", "overdamped", "unstable"),
and the eigen-solutions' residuals; and the static margin: stable,
static_stiffness_min_nm_per_rad (smallest eigenvalue of Kt = K + K_o + dg/dq), softest_direction.)");
  m.def("frequency_response", &frequency_response_dict, py::arg("params"),
        py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0}, py::arg("frequencies_hz"), py::kw_only(),
        py::arg("allow_unstable") = false,
        R"(Frequency response at rest, H(w) = (Kt - w^2 M + i w B)^-1: a dict with frequency_hz (N,),
joint (N, 3, 3) complex [rad/(N m)], joint[k, out, in], and pointing (N, 3): the pointing
direction's peak excursion per N m at each input joint [rad/(N m)]; and the rest's static
stability: stable, static_stiffness_min_nm_per_rad (smallest eigenvalue of Kt), softest_direction.
At a rest that is not stable it raises ValueError naming the eigenvalue and the posture, unless
allow_unstable=True, which computes it with a RuntimeWarning.)");
  m.def("simulate_tremor", &tremor_dict, py::arg("params"), py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0},
        py::arg("amplitude_nm") = std::vector<double>{0.0, 0.01, 0.01}, py::arg("frequency_hz") = 6.0,
        py::arg("band_hz") = py::none(), py::arg("components") = 64, py::arg("seed") = 1ull,
        py::arg("duration") = 5.0, py::arg("transient") = 3.0, py::arg("dt") = 0.0, py::kw_only(),
        py::arg("allow_unstable") = false,
        R"(Tremor in the time domain, as `wristlab tremor`: the full model at rest at posture_deg [deg]
under its holding torque plus a sinusoid of amplitude_nm [N m per joint] at frequency_hz, or a
band (band_hz = (low, high), `components` sinusoids with seeded phases, the same RMS). Returns
t [s], q (N, 3) [rad], and over the last `duration` seconds joint_peak, joint_rms (3,) [rad],
pointing_peak, pointing_rms [rad]; growth (the RMS excursion of the window's second half over
its first; NaN when a half is shorter than the longest driven period), offset (the window's mean
distance from the rest over its oscillation's RMS) and steady_state; and the rest's stable,
static_stiffness_min_nm_per_rad, softest_direction. At a rest that is not stable, or when the
response keeps growing (growth > 2) or has drifted away (offset > 1), it raises ValueError,
unless allow_unstable=True, which returns it with a RuntimeWarning.)");
}

}  // namespace wristlab::python
