// The analyses of recorded (or synthetic) movements from Python: the Chapter 2 torque analysis
// and the Section 3.2.1 pointing analysis, run without the GIL, their tables returned in memory.
#include <filesystem>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/recordings/pointing_report.hpp"
#include "wristlab/recordings/torque_report.hpp"

namespace wristlab::python {
namespace {

std::string path_of(const py::handle& p) {
  return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>();
}

// The [recordings] options of a dict (its keys as in a config), over `base`.
RecordingOptions recording_options(const py::handle& dict, RecordingOptions base) {
  const toml::table table = toml_table_from_dict(dict, "recordings");
  TomlOptions t(&table, "<recordings>", "recordings");
  read_options(t, base);
  return base;
}

py::dict analyze_torques(const py::handle& config, const std::string& params, bool degrees,
                         const std::optional<std::string>& out, const py::object& recordings) {
  TorqueStudyConfig c;
  if (py::isinstance<py::dict>(config)) {
    const toml::table table = toml_table_from_dict(config, "");
    c = parse_torque_study(table, toml_text(table), "<dict>", std::filesystem::current_path().string());
  } else {
    const std::string path = path_of(config);
    RecordingOptions ro;
    ro.angle_unit = degrees ? AngleUnit::kDegrees : AngleUnit::kRadians;
    c = path.ends_with(".toml") ? load_torque_study(path) : torque_study_of_recording(path, params, ro);
  }
  // The keys given replace the config's [recordings] values.
  if (!recordings.is_none()) c.recording = recording_options(recordings, c.recording);
  TorqueStudyResult r;
  {
    py::gil_scoped_release nogil;
    r = run_torque_study(c);
    if (out) c.output_dir = *out;
    if (out) write_torque_study(c, r, *out);
  }
  std::ostringstream movements;
  write_movements_csv(movements, r.movements);
  py::dict d;
  d["summary"] = from_json(torque_summary_json(c, r));
  d["movements_csv"] = movements.str();
  return d;
}

py::dict analyze_pointing(const py::handle& config, const std::optional<std::string>& out,
                          const py::object& recordings) {
  PointingStudyConfig c;
  if (py::isinstance<py::dict>(config)) {
    const toml::table table = toml_table_from_dict(config, "");
    c = parse_pointing_study(table, toml_text(table), "<dict>", std::filesystem::current_path().string());
  } else {
    c = load_pointing_study(path_of(config));
  }
  if (!recordings.is_none()) c.recording = recording_options(recordings, c.recording);
  if (out) c.output_dir = *out;
  PointingStudyResult r;
  {
    py::gil_scoped_release nogil;
    r = run_pointing_study(c);
    if (out) write_pointing_study(c, r, *out);
  }
  std::ostringstream movements;
  write_pointing_movements_csv(movements, r.analysis.movements);
  py::dict d;
  d["summary"] = from_json(pointing_summary_json(c, r));
  d["movements_csv"] = movements.str();
  return d;
}

}  // namespace

void bind_recordings(py::module_& m) {
  m.def("_analyze_torques", &analyze_torques, py::arg("config"), py::arg("params") = "mean",
        py::arg("degrees") = false, py::arg("out") = py::none(), py::arg("recordings") = py::none(),
        "summary and movements.csv text of the torque analysis; wristlab.analyze_torques wraps it.");
  m.def("_analyze_pointing", &analyze_pointing, py::arg("config"), py::arg("out") = py::none(),
        py::arg("recordings") = py::none(),
        "summary and movements.csv text of the pointing analysis; wristlab.analyze_pointing wraps it.");
}

}  // namespace wristlab::python
