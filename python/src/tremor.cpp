// The model at rest: modes, frequency response and tremor simulation (docs/tremor.md), as the
// modes, frequency-response and tremor commands compute them.
#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/modes.hpp"
#include "wristlab/model/tremor.hpp"

namespace wristlab::python {
namespace {

Eigen::Vector3d rest_posture(const py::handle& posture_deg) {
  return joint_vector(posture_deg, "posture_deg") * kDeg;
}

py::dict modes_dict(const py::object& params, const py::handle& posture_deg) {
  const ModalAnalysis a = modal_analysis(linearize_at_rest(DynamicsModel(parameters_argument(params)), rest_posture(posture_deg)));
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
  return d;
}

py::dict frequency_response_dict(const py::object& params, const py::handle& posture_deg,
                                 const py::object& frequencies_hz) {
  const Parameters p = parameters_argument(params);
  const Eigen::Vector3d q0 = rest_posture(posture_deg);
  const py::array_t<double, py::array::c_style | py::array::forcecast> f =
      py::module_::import("numpy").attr("asarray")(frequencies_hz, "float64");
  if (f.ndim() != 1 || f.size() == 0) throw InputError("frequencies_hz: expected a non-empty 1-D array [Hz]");
  std::vector<double> freqs(f.data(), f.data() + f.size());
  for (double x : freqs)
    if (!std::isfinite(x) || !(x > 0.0)) throw InputError("frequencies_hz: every frequency must be finite and positive [Hz]");
  std::vector<FrequencyResponsePoint> r;
  {
    py::gil_scoped_release nogil;
    r = frequency_response(linearize_at_rest(DynamicsModel(p), q0), freqs);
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
  return d;
}

py::dict tremor_dict(const py::object& params, const py::handle& posture_deg, const py::handle& amplitude_nm,
                     double frequency_hz, const py::object& band_hz, int components, unsigned long long seed,
                     double duration, double transient, double dt) {
  const Parameters p = parameters_argument(params);
  const Eigen::Vector3d q0 = rest_posture(posture_deg);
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
  return d;
}

}  // namespace

void bind_tremor(py::module_& m) {
  m.def("modes", &modes_dict, py::arg("params"), py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0},
        R"(Modes of the model linearised at rest at posture_deg (alpha, beta, gamma) [deg], as
`wristlab modes`: a dict of arrays, one entry per mode sorted by natural frequency:
natural_frequency_hz, damping_ratio, damped_frequency_hz, undamped_frequency_hz, shape
((modes, 3), M-normalised [1/sqrt(kg m^2)]), kind ("underdamped", "overdamped", "unstable"),
and the eigen-solutions' residuals.)");
  m.def("frequency_response", &frequency_response_dict, py::arg("params"),
        py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0}, py::arg("frequencies_hz"),
        R"(Frequency response at rest, H(w) = (Kt - w^2 M + i w B)^-1: a dict with frequency_hz (N,),
joint (N, 3, 3) complex [rad/(N m)], joint[k, out, in], and pointing (N, 3): the pointing
direction's peak excursion per N m at each input joint [rad/(N m)].)");
  m.def("simulate_tremor", &tremor_dict, py::arg("params"), py::arg("posture_deg") = std::vector<double>{0.0, 0.0, 0.0},
        py::arg("amplitude_nm") = std::vector<double>{0.0, 0.01, 0.01}, py::arg("frequency_hz") = 6.0,
        py::arg("band_hz") = py::none(), py::arg("components") = 64, py::arg("seed") = 1ull,
        py::arg("duration") = 5.0, py::arg("transient") = 3.0, py::arg("dt") = 0.0,
        R"(Tremor in the time domain, as `wristlab tremor`: the full model at rest at posture_deg [deg]
under its holding torque plus a sinusoid of amplitude_nm [N m per joint] at frequency_hz, or a
band (band_hz = (low, high), `components` sinusoids with seeded phases, the same RMS). Returns
t [s], q (N, 3) [rad], and over the last `duration` seconds joint_peak, joint_rms (3,) [rad],
pointing_peak, pointing_rms [rad].)");
}

}  // namespace wristlab::python
