// wristlab.Parameters: the model's parameters (Table 2-3) from presets, TOML files and dicts,
// read by the library's parameter-file reader so that every check and message is the same.
#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"

namespace wristlab::python {
namespace {

py::dict to_dict(const Parameters& p) {
  py::dict d;
  for (const ParameterField* f : fields_in_use(p)) d[py::str(f->name)] = f->get(p);
  return d;
}

Parameters from_dict(const py::dict& d, const std::string& source) {
  return parameters_from_toml(toml_table_from_dict(d, ""), source, "");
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
parameter names (explicit values) and NAME_scale factors (applied after the explicit values).
Unknown keys, non-numbers and parameter sets that are not physical raise ValueError.)");
  c.def("to_dict", &to_dict,
        "Every parameter by name (Table 2-3 order, then g), then a tool's and an orthosis's entries "
        "(\"tool.mass_kg\", ..., \"orthosis.K_aa\", ...) when there is one; SI units.");
  c.def(
      "with_values",
      [](const Parameters& p, const py::kwargs& kw) {
        if (kw.contains("preset")) throw InputError("with_values: 'preset' is not a parameter (use Parameters.preset)");
        py::dict d = to_dict(p);
        for (const auto& [k, v] : kw) d[k] = v;
        return from_dict(d, "<with_values>");
      },
      R"(A copy with some parameters changed, by name (K_aa=0.8) or by factor (K_aa_scale=3, applied
after the explicit values), checked as a parameter file is.)");
  for (const ParameterField& f : parameter_fields())
    c.def_property_readonly(f.name.c_str(), [get = f.get](const Parameters& p) { return get(p); },
                            ("[" + f.unit + "]").c_str());
  c.def_property_readonly("K", [](const Parameters& p) { return Eigen::Matrix3d(p.K); }, "Joint stiffness [N m/rad], 3x3");
  c.def_property_readonly("B", [](const Parameters& p) { return Eigen::Matrix3d(p.B); }, "Joint damping [N m s/rad], 3x3");
  c.def("__eq__", [](const Parameters& a, const Parameters& b) {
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
