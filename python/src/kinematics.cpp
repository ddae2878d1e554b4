// Pointing directions, screen coordinates, the virtual targets of the study and the postures
// that point at them.
#include <sstream>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab::python {
namespace {

// f applied to every joint vector of q, each result of `width` numbers.
template <int Width, class F>
py::array_t<double> per_state(const py::handle& q_in, F f) {
  const JointArray q(q_in, "q");
  py::array_t<double> out = q.single() ? py::array_t<double>(Width)
                                       : py::array_t<double>({static_cast<py::ssize_t>(q.rows()), py::ssize_t{Width}});
  double* d = out.mutable_data();
  py::gil_scoped_release nogil;
  for (std::size_t i = 0; i < q.rows(); ++i) {
    const Eigen::Matrix<double, Width, 1> v = f(q.row(i));
    for (int k = 0; k < Width; ++k) d[Width * i + k] = v[k];
  }
  return out;
}

Eigen::Vector3d posture_for(const Target& t, double alpha) {
  if (!std::isfinite(alpha)) throw InputError("posture_for: alpha must be finite");
  const std::optional<Eigen::Vector3d> q = posture_for_screen_point(alpha, t.screen);
  if (!q) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "posture_for: no posture with alpha = " << alpha << " rad points at the target at angle "
        << t.angle_deg << " deg, radius " << t.radius_deg << " deg (Eq. 3-7/3-8 leave their domain)";
    throw InputError(msg.str());
  }
  return *q;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  m.def("pointing_direction", [](const py::handle& q) { return per_state<3>(q, pointing_direction); }, py::arg("q"),
        R"(The hand's unit pointing direction in the world (Eq. 3-12) for postures q [rad] of shape
(3,) or (N, 3). World frame: x normal to the palm, y along the forearm towards the elbow,
z up (towards the thumb); at neutral the hand points along -y.)");
  m.def("screen_coordinates", [](const py::handle& q) { return per_state<2>(q, screen_coordinates); }, py::arg("q"),
        R"(Screen coordinates (x_s, y_s) of the pointing direction, Eq. 3-1/3-2 with C = 1 (unit
distance), for postures q [rad] of shape (3,) or (N, 3): shape (2,) or (N, 2).)");

  py::class_<Target>(m, "Target", R"(A virtual target of the redundancy study (Section 3.2.2, Figure 3-4).)")
      .def(py::init(&make_target), py::arg("angle_deg"), py::arg("radius_deg") = 15.0,
           R"(The target at angle_deg (0 = radial deviation, clockwise through extension at 90) and
radius_deg (rotation of the pointing direction from neutral, in (0, 90)).)")
      .def_readonly("angle_deg", &Target::angle_deg, "Target angle [deg], 0 = radial deviation, clockwise")
      .def_readonly("radius_deg", &Target::radius_deg, "Rotation of the pointing direction from neutral [deg]")
      .def_readonly("direction", &Target::direction, "Unit pointing direction in the world, shape (3,)")
      .def_readonly("screen", &Target::screen, "Screen coordinates (x_s, y_s), Eq. 3-1/3-2 with C = 1, shape (2,)")
      .def("__repr__", [](const Target& t) {
        return "Target(angle_deg=" + py::repr(py::float_(t.angle_deg)).cast<std::string>() +
               ", radius_deg=" + py::repr(py::float_(t.radius_deg)).cast<std::string>() + ")";
      })
      .def(py::pickle([](const Target& t) { return py::make_tuple(t.angle_deg, t.radius_deg); },
                      [](const py::tuple& s) { return make_target(s[0].cast<double>(), s[1].cast<double>()); }));
  m.def("targets", &make_targets, py::arg("count") = 72, py::arg("radius_deg") = 15.0,
        R"(count targets evenly spaced from angle 0 at radius_deg [deg] (Section 3.2.2: 72 targets,
5 deg apart, at 15 deg), as a study config's [targets] makes them.)");
  m.def("posture_for", &posture_for, py::arg("target"), py::arg("alpha"),
        R"(Eq. 3-7/3-8: the posture (alpha, beta, gamma) [rad] whose FE and RUD point the hand at the
target for the given PS angle alpha [rad]. ValueError where no such posture exists.)");
}

}  // namespace wristlab::python
