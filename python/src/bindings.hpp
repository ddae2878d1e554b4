#pragma once
// What the binding files share: each concept's bind_* function (called by module.cpp) and the
// conversions between NumPy arrays, Python dicts and the library's types. Bad input raises
// InputError (ValueError in Python) naming the argument.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "wristlab/model/parameters.hpp"

namespace py = pybind11;

namespace wristlab::python {

void bind_parameters(py::module_& m);
void bind_dynamics(py::module_& m);
void bind_kinematics(py::module_& m);
void bind_hypotheses(py::module_& m);
void bind_study(py::module_& m);
void bind_recordings(py::module_& m);
void bind_tremor(py::module_& m);
void bind_control(py::module_& m);
void bind_variability(py::module_& m);

/// A checked view of joint vectors: an array-like of shape (3,) (one state) or (N, 3), of a
/// real dtype (integers and floats; booleans, complex numbers, objects and strings refused),
/// every value finite, held as C-contiguous float64.
class JointArray {
 public:
  /// `name` names the argument in errors, e.g. "q".
  JointArray(const py::handle& values, const char* name);
  std::size_t rows() const { return rows_; }
  bool single() const { return single_; }  ///< given as shape (3,)
  Eigen::Vector3d row(std::size_t i) const {
    const double* d = data_ + 3 * i;
    return {d[0], d[1], d[2]};
  }

 private:
  py::array_t<double, py::array::c_style> array_;
  const double* data_ = nullptr;
  std::size_t rows_ = 0;
  bool single_ = false;
};

/// One joint vector (shape (3,)).
Eigen::Vector3d joint_vector(const py::handle& values, const char* name);

/// A new float64 array of `rows` joint vectors, shape (3,) when `single`, else (rows, 3).
py::array_t<double> joint_output(std::size_t rows, bool single);

/// A Python value (dict, list, str, int, float, bool) as TOML; `key` names it in errors.
toml::table toml_table_from_dict(const py::handle& dict, const std::string& key);
/// TOML text of a table (what a config dict is read as).
std::string toml_text(const toml::table& table);

/// JSON as Python objects (dicts, lists, str, float, int, bool, None).
py::object from_json(const nlohmann::json& j);

/// Parameters given as a Parameters object, a preset name or a parameter file path.
Parameters parameters_argument(const py::handle& value);

}  // namespace wristlab::python
