// Running a redundancy study from Python: the config from a file or a dict, the run without
// the GIL (Python hypotheses take it per target), progress on sys.stderr, Ctrl-C checked while
// it runs, and the outputs returned in memory (written as well when `out` is given).
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/progress.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/variability_report.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab::python {
namespace {

StudyConfig study_config(const py::handle& config) {
  if (py::isinstance<py::dict>(config)) {
    const toml::table table = toml_table_from_dict(config, "");
    return parse_study_config(table, toml_text(table), "<dict>", std::filesystem::current_path().string());
  }
  return load_study_config(py::str(py::module_::import("os").attr("fspath")(config)).cast<std::string>());
}

py::dict run(const py::handle& config_in, const std::optional<std::string>& out, const std::optional<int>& threads) {
  StudyConfig config = study_config(config_in);
  if (out) config.output_dir = *out;
  if (threads && *threads < 0) throw InputError("threads must be >= 0 (0: one per hardware thread)");

  // Progress and Ctrl-C are handled on the calling thread's progress ticks, under the GIL.
  const py::object err = py::module_::import("sys").attr("stderr");
  ProgressPrinter printer("run", err.attr("isatty")().cast<bool>(), [&err](std::string_view text) {
    err.attr("write")(std::string(text));
    err.attr("flush")();
  });
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> interrupted;
  StudyRunOptions ro;
  if (threads) config.threads = *threads;
  ro.threads = config.threads;
  ro.stop_requested = [&stop] { return stop.load(); };
  ro.on_progress = [&](const StudyProgress& p) {
    py::gil_scoped_acquire gil;
    if (interrupted) return;
    if (PyErr_CheckSignals() != 0) {
      interrupted.emplace();
      stop = true;
      return;
    }
    printer(p);
  };
  StudyResult result;
  {
    py::gil_scoped_release nogil;
    result = run_study(config, ro);
  }
  if (interrupted) throw *interrupted;
  if (out) write_study_outputs(config, result, *out);
  py::dict d;
  d["summary"] = from_json(summary_json(config, result));
  d["predictions_csv"] = predictions_csv(config, result);
  if (result.movements) d["trajectories_csv"] = trajectories_csv(config, result);
  if (config.trials) {
    d["variability_csv"] = variability_csv(config, result);
    d["variability_end_csv"] = variability_end_csv(config, result);
  }
  d["output_dir"] = config.output_dir;
  return d;
}

}  // namespace

void bind_study(py::module_& m) {
  m.def("_run_study", &run, py::arg("config"), py::arg("out") = py::none(), py::arg("threads") = py::none(),
        "The study's summary (as Python objects) and predictions.csv text; wristlab.run_study wraps it.");
}

}  // namespace wristlab::python
