// The extension module wristlab._wristlab: each concept binds itself (bindings.hpp); the
// library's exceptions become Python's.
#include "wristlab/hypotheses/builtin.hpp"
#include "bindings.hpp"

#include "wristlab/common/error.hpp"
#include "wristlab/io/share_dir.hpp"

PYBIND11_MODULE(_wristlab, m) {
  m.doc() = "wristlab: dynamics and control of wrist and forearm movements (Peaden 2013), the C++ core";
  m.attr("__version__") = WRISTLAB_VERSION;
  wristlab::register_builtin_hypotheses();
  // The configs, data and plot scripts (io/share_dir: WRISTLAB_DATA_DIR, the source tree from the
  // build folder, or the installation's share folder).
  m.def("_share_dir", &wristlab::share_dir);
  // Bad input: ValueError with the command line's message; a failed numerical method: RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wristlab::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const wristlab::NumericalError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  wristlab::python::bind_parameters(m);
  wristlab::python::bind_dynamics(m);
  wristlab::python::bind_kinematics(m);
  wristlab::python::bind_hypotheses(m);
  wristlab::python::bind_study(m);
  wristlab::python::bind_recordings(m);
  wristlab::python::bind_tremor(m);
  wristlab::python::bind_control(m);
  wristlab::python::bind_variability(m);
}
