// Conversions between Python values and the library's: joint arrays, TOML tables, JSON.
#include <cmath>
#include <sstream>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"

namespace wristlab::python {
namespace {

const char* kJointNames[3] = {"alpha", "beta", "gamma"};

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

JointArray::JointArray(const py::handle& values, const char* name) {
  const py::array given = py::module_::import("numpy").attr("asarray")(values);
  const char kind = given.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(std::string(name) + ": expected real numbers, got dtype " +
                     py::str(given.dtype()).cast<std::string>());
  if (!((given.ndim() == 1 && given.shape(0) == 3) || (given.ndim() == 2 && given.shape(1) == 3)))
    throw InputError(std::string(name) + ": expected shape (3,) or (N, 3) (alpha, beta, gamma), got " +
                     shape_of(given));
  array_ = py::array_t<double, py::array::c_style>::ensure(given);
  if (!array_) throw py::error_already_set();
  single_ = given.ndim() == 1;
  rows_ = single_ ? 1 : static_cast<std::size_t>(given.shape(0));
  data_ = array_.data();
  for (std::size_t i = 0; i < 3 * rows_; ++i)
    if (!std::isfinite(data_[i])) {
      std::ostringstream msg;
      msg.precision(17);
      msg << name;
      if (!single_) msg << " row " << i / 3;
      msg << ", column '" << kJointNames[i % 3] << "': " << data_[i] << " is not finite";
      throw InputError(msg.str());
    }
}

Eigen::Vector3d joint_vector(const py::handle& values, const char* name) {
  const JointArray a(values, name);
  if (!a.single()) throw InputError(std::string(name) + ": expected one joint vector of shape (3,)");
  return a.row(0);
}

py::array_t<double> joint_output(std::size_t rows, bool single) {
  if (single) return py::array_t<double>(3);
  return py::array_t<double>({static_cast<py::ssize_t>(rows), py::ssize_t{3}});
}

namespace {

toml::array toml_array_from(const py::handle& list, const std::string& path);

// One Python value as a TOML value, handed to `put` (a table's or an array's insertion).
template <class Put>
void convert(const py::handle& v, const std::string& path, Put put) {
  const py::module_ np = py::module_::import("numpy");
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, np.attr("bool_"))) {
    put(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v) || py::isinstance(v, np.attr("integer"))) {
    put(v.cast<long long>());
  } else if (py::isinstance<py::float_>(v) || py::isinstance(v, np.attr("floating"))) {
    put(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    put(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    put(toml_table_from_dict(v, path));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    put(toml_array_from(v, path));
  } else if (py::isinstance<py::array>(v)) {
    put(toml_array_from(v.attr("tolist")(), path));
  } else {
    throw InputError("key '" + path + "': a " + py::str(v.get_type().attr("__name__")).cast<std::string>() +
                     " cannot be written in TOML (use a dict, list, str, int, float or bool)");
  }
}

toml::array toml_array_from(const py::handle& list, const std::string& path) {
  toml::array arr;
  std::size_t i = 0;
  for (const py::handle item : list)
    convert(item, path + "[" + std::to_string(i++) + "]", [&arr](auto&& x) { arr.push_back(std::move(x)); });
  return arr;
}

}  // namespace

toml::table toml_table_from_dict(const py::handle& dict, const std::string& key) {
  if (!py::isinstance<py::dict>(dict))
    throw InputError((key.empty() ? std::string("the config") : "key '" + key + "'") + " must be a dict");
  toml::table t;
  for (const auto& [k, v] : dict.cast<py::dict>()) {
    if (!py::isinstance<py::str>(k)) throw InputError("keys must be strings (in '" + key + "')");
    const std::string name = k.cast<std::string>();
    convert(v, key.empty() ? name : key + "." + name, [&t, &name](auto&& x) { t.insert_or_assign(name, std::move(x)); });
  }
  return t;
}

std::string toml_text(const toml::table& table) {
  std::ostringstream os;
  os << toml::toml_formatter(table, toml::toml_formatter::default_flags & ~toml::format_flags::indentation);
  return os.str() + "\n";
}

py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

Parameters parameters_argument(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return resolve_parameters(value.cast<std::string>());
  try {
    return value.cast<Parameters>();
  } catch (const py::cast_error&) {
    throw InputError("params: expected Parameters, a preset name (male, female, mean) or a parameter file, got " +
                     py::str(value.get_type().attr("__name__")).cast<std::string>());
  }
}

}  // namespace wristlab::python
