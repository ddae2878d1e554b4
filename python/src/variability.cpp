// wristlab.ucm(): the uncontrolled-manifold analysis (variability/ucm.hpp) of trials already on
// a common grid of normalised time.
#include <cmath>
#include <sstream>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab::python {
namespace variability_bindings {

using Array = py::array_t<double, py::array::c_style>;

// The five arrays of one set of sums per time, each of shape (T,) or (targets, T).
py::dict values_dict(const std::vector<std::vector<UcmSums>>& sums, bool per_target) {
  const py::ssize_t nk = static_cast<py::ssize_t>(sums.size()), nt = static_cast<py::ssize_t>(sums.at(0).size());
  std::vector<py::ssize_t> shape = per_target ? std::vector<py::ssize_t>{nk, nt} : std::vector<py::ssize_t>{nt};
  Array v_ucm(shape), v_ort(shape), v_tot(shape), dv(shape), dvz(shape);
  double* p[5] = {v_ucm.mutable_data(), v_ort.mutable_data(), v_tot.mutable_data(), dv.mutable_data(), dvz.mutable_data()};
  for (py::ssize_t k = 0; k < nk; ++k)
    for (py::ssize_t t = 0; t < nt; ++t) {
      const UcmValues v = ucm_values(sums[static_cast<std::size_t>(k)][static_cast<std::size_t>(t)]);
      const py::ssize_t i = k * nt + t;
      p[0][i] = v.v_ucm;
      p[1][i] = v.v_ort;
      p[2][i] = v.v_tot;
      p[3][i] = v.dv;
      p[4][i] = v.dvz;
    }
  py::dict d;
  d["v_ucm"] = v_ucm;
  d["v_ort"] = v_ort;
  d["v_tot"] = v_tot;
  d["dv"] = dv;
  d["dvz"] = dvz;
  return d;
}

py::dict ucm(const py::handle& trials, int ddof) {
  if (ddof != 0 && ddof != 1) throw InputError("ddof: expected 0 or 1, got " + std::to_string(ddof));
  const py::array given = py::module_::import("numpy").attr("asarray")(trials);
  const char kind = given.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError("trials: expected real numbers, got dtype " + py::str(given.dtype()).cast<std::string>());
  if (!((given.ndim() == 3 || given.ndim() == 4) && given.shape(given.ndim() - 1) == 3))
    throw InputError("trials: expected shape (N, T, 3) or (targets, N, T, 3) [rad], got " +
                     py::str(py::tuple(given.attr("shape"))).cast<std::string>());
  const bool many = given.ndim() == 4;
  const py::ssize_t nk = many ? given.shape(0) : 1, n = given.shape(many ? 1 : 0), nt = given.shape(many ? 2 : 1);
  if (n - ddof < 1 || n < 2)
    throw InputError("trials: " + std::to_string(n) + " trial(s) per target; at least 2 are needed (and more than ddof)");
  if (nt < 1 || nk < 1) throw InputError("trials: no samples");
  const Array a = Array::ensure(given);
  if (!a) throw py::error_already_set();
  const double* d = a.data();
  for (py::ssize_t i = 0; i < nk * n * nt * 3; ++i)
    if (!std::isfinite(d[i])) {
      std::ostringstream msg;
      const py::ssize_t s = i / 3;
      msg << "trials[";
      if (many) msg << s / (n * nt) << ", ";
      msg << (s / nt) % n << ", " << s % nt << ", " << i % 3 << "]: " << d[i] << " is not finite";
      throw InputError(msg.str());
    }
  std::vector<std::vector<UcmSums>> sums(static_cast<std::size_t>(nk), std::vector<UcmSums>(static_cast<std::size_t>(nt)));
  std::vector<Eigen::Vector3d> at(static_cast<std::size_t>(n));
  for (py::ssize_t k = 0; k < nk; ++k)
    for (py::ssize_t t = 0; t < nt; ++t) {
      for (py::ssize_t i = 0; i < n; ++i) {
        const double* q = d + ((k * n + i) * nt + t) * 3;
        at[static_cast<std::size_t>(i)] = Eigen::Vector3d(q[0], q[1], q[2]);
      }
      sums[static_cast<std::size_t>(k)][static_cast<std::size_t>(t)] = ucm_sums(at, ddof);
    }
  py::dict out = values_dict(sums, many);
  if (many) {
    std::vector<std::vector<UcmSums>> pooled(1, std::vector<UcmSums>(static_cast<std::size_t>(nt)));
    for (const auto& s : sums)
      for (std::size_t t = 0; t < s.size(); ++t) pooled[0][t] = pooled[0][t] + s[t];
    out["pooled"] = values_dict(pooled, false);
  }
  return out;
}

}  // namespace variability_bindings

void bind_variability(py::module_& m) {
  m.def("ucm", &variability_bindings::ucm, py::arg("trials"), py::arg("ddof") = 0,
        R"(The uncontrolled-manifold analysis (Scholz & Schoner 1999) of trials on a common grid of
normalised time: `trials` of shape (N, T, 3) (one target) or (targets, N, T, 3), joint angles
(alpha, beta, gamma) [rad]. The task Jacobian is that of the screen coordinates (Eq. 3-1/3-2) at
each target's mean posture at each time. Returns a dict of arrays v_ucm, v_ort, v_tot [rad^2],
dv and dvz of shape (T,) or (targets, T); for 4-dimensional input also `pooled`, the same five of
shape (T,), from the sums of squares added over targets. ddof = 0 divides by N, 1 by N - 1.
Where all trials coincide the v's are 0 and dv, dvz NaN; dvz is +-inf at dv's bounds.)");
}

}  // namespace wristlab::python
