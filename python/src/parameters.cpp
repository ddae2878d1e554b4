// wristlab.Parameters: the model's parameters (Table 2-3) from presets, TOML files and dicts,
// read by the library's parameter-file reader so that every check and message is the same.
#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"

namespace wristlab::python {
namespace {

constexpr const char* kLimits = "stiffness_limits";

// The stiffness limits' arrays by their keys ("k_plus": [..]), from their declaration.
struct LimitArrays {
  py::dict& out;
  std::string prefix;
  void operator()(std::string_view key, std::vector<double>& v, Range, std::string_view, std::string_view) {
    out[py::str(prefix + std::string(key))] = py::cast(v);
  }
};

py::dict to_dict(const Parameters& p) {
  py::dict d;
  for (const ParameterField* f : fields_in_use(p))
    if (!f->name.starts_with(std::string(kLimits) + ".")) d[py::str(f->name)] = f->get(p);
  if (p.stiffness_limits) {
    StiffnessLimits limits = *p.stiffness_limits;
    LimitArrays arrays{d, std::string(kLimits) + "."};
    limits.fields(arrays);
  }
  return d;
}

// The dict as a parameter table: "stiffness_limits.KEY" arrays (to_dict's spelling) and a
// "stiffness_limits" dict go into one [stiffness_limits] table; single entries
// ("stiffness_limits.k_plus_beta") stay fields.
Parameters from_dict(const py::dict& d, const std::string& source) {
  py::dict flat, limits;
  bool has_limits = false;
  const std::string prefix = std::string(kLimits) + ".";
  for (const auto& [k, v] : d) {
    const std::string key = py::isinstance<py::str>(k) ? k.cast<std::string>() : "";
    const bool array = !py::isinstance<py::str>(v) && py::hasattr(v, "__len__");
    if (key.starts_with(prefix) && array) {
      limits[py::str(key.substr(prefix.size()))] = v;
      has_limits = true;
    } else if (key == kLimits && py::isinstance<py::dict>(v)) {
      for (const auto& [lk, lv] : v.cast<py::dict>()) limits[lk] = lv;
      has_limits = true;
    } else {
      flat[k] = v;
    }
  }
  if (has_limits) flat[kLimits] = limits;
  return parameters_from_toml(toml_table_from_dict(flat, ""), source, "");
}

}  // namespace

void bind_parameters(py::module_& m) {
  py::class_<Parameters> c(m, "Parameters", R"(The model's parameters (Table 2-3 of the thesis), SI units.

Every parameter is a read-only attribute under its Table 2-3 name: m [kg], l [m],
I_Hx, I_Hy, I_Hz, I_Ay [kg m^2], K_aa ... K_gg [N m/rad], B_aa ... B_gg [N m s/rad],
g [m/s^2]; K and B are also given whole as 3x3 arrays. Joint order (alpha, beta, gamma) =
(PS, FE, RUD). Build one with Parameters.preset, from_toml or from_dict; derive one with
with_values.)");
  c.def_static("preset", [](const std::string& name) { return preset_parameters(name); }, py::arg("name"),
               R"(Table 2-3's "male" or "female" column, or their "mean" (Chapter 3's default).)");
  c.def_static("from_toml", [](const std::string& path) { return load_parameters_file(path); }, py::arg("path"),
               R"(A parameter file: preset = "mean" plus any parameter by name (K_aa = 0.8) or as a
factor (K_aa_scale = 3), at the root or under [parameters]. ValueError names file:line:column.)");
  c.def_static("from_dict", [](const py::dict& d) { return from_dict(d, "<dict>"); }, py::arg("values"),
               R"(Parameters from a dict with the keys of a parameter file: "preset" (default "mean"),
parameter names (explicit values) and NAME_scale factors (applied after the explicit values);
"stiffness_limits": {"k_plus": [..], ...} (or to_dict's "stiffness_limits.k_plus": [..]) for
the large-angle stiffness, keys left out at their defaults (docs/model.md).
Unknown keys, non-numbers and parameter sets that are not physical raise ValueError.)");
  c.def("to_dict", &to_dict,
        "Every parameter by name (Table 2-3 order, then g), then a tool's and an orthosis's entries "
        "(\"tool.mass_kg\", ..., \"orthosis.K_aa\", ...) when there is one, then the stiffness "
        "limits' arrays (\"stiffness_limits.theta_minus_deg\", ..., \"stiffness_limits.width_deg\", "
        "lists of 3) when there are; SI units but for the limits' degrees.");
  c.def(
      "with_values",
      [](const Parameters& p, const py::kwargs& kw) {
        if (kw.contains("preset")) throw InputError("with_values: 'preset' is not a parameter (use Parameters.preset)");
        py::dict d = to_dict(p);
        for (const auto& [k, v] : kw) {
          // stiffness_limits={"k_plus": [..]} changes those arrays, keeping the others.
          if (k.cast<std::string>() == kLimits && py::isinstance<py::dict>(v)) {
            for (const auto& [lk, lv] : v.cast<py::dict>()) d[py::str(std::string(kLimits) + "." + lk.cast<std::string>())] = lv;
            continue;
          }
          d[k] = v;
        }
        return from_dict(d, "<with_values>");
      },
      R"(A copy with some parameters changed, by name (K_aa=0.8) or by factor (K_aa_scale=3, applied
after the explicit values), checked as a parameter file is. stiffness_limits={"k_plus": [20, 20,
20]} sets arrays of the large-angle stiffness (turning it on, the rest at their defaults).)");
  for (const ParameterField& f : parameter_fields())
    c.def_property_readonly(f.name.c_str(), [get = f.get](const Parameters& p) { return get(p); },
                            ("[" + f.unit + "]").c_str());
  c.def_property_readonly("K", [](const Parameters& p) { return Eigen::Matrix3d(p.K); }, "Joint stiffness [N m/rad], 3x3");
  c.def_property_readonly("B", [](const Parameters& p) { return Eigen::Matrix3d(p.B); }, "Joint damping [N m s/rad], 3x3");
  c.def_property_readonly(
      "stiffness_limits",
      [](const Parameters& p) -> py::object {
        if (!p.stiffness_limits) return py::none();
        py::dict d;
        StiffnessLimits limits = *p.stiffness_limits;
        LimitArrays arrays{d, ""};
        limits.fields(arrays);
        return d;
      },
      "The large-angle stiffness's arrays (theta_minus_deg, theta_plus_deg, k_minus, k_plus, width_deg), "
      "or None for the linear stiffness");
  c.def("__eq__", [](const Parameters& a, const Parameters& b) {
    if (a.stiffness_limits != b.stiffness_limits) return false;
    for (const auto* list : {&parameter_fields(), &attachment_fields()})
      for (const ParameterField& f : *list)
        if (f.get(a) != f.get(b)) return false;
    return true;
  });
  c.def("__repr__", [](const Parameters& p) {
    // Python's shortest round-trip spelling of each value.
    std::string s = "Parameters(";
    for (const ParameterField* f : fields_in_use(p))
      s += (s.size() > 11 ? ", " : "") + f->name + "=" + py::repr(py::float_(f->get(p))).cast<std::string>();
    return s + ")";
  });
  c.def(py::pickle([](const Parameters& p) { return to_dict(p); },
                   [](const py::dict& d) { return from_dict(d, "<pickle>"); }));
}

}  // namespace wristlab::python
