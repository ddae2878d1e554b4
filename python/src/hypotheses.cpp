// The hypotheses of the redundancy study from Python: listing them, one prediction, and
// hypotheses written in Python registered like built-in ones. A Python hypothesis runs under
// the GIL (one target at a time); the built-in ones run without it.
#include <cmath>
#include <numbers>

#include "bindings.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab::python {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A hypothesis whose predict(params, target) is a Python callable returning the final posture
// (3 radians) or a dict with "posture" and optionally "cost", "status" and "reason".
class PythonHypothesis : public Hypothesis {
 public:
  PythonHypothesis(std::string name, PyObject* predict) : name_(std::move(name)), predict_(predict) {}

  Prediction predict(const Parameters& params, const Target& target, const PredictionRequest&) const override {
    py::gil_scoped_acquire gil;
    std::string failure;
    try {
      return to_prediction(predict_(params, target), target);
    } catch (py::error_already_set& e) {
      // One line, "TypeName: message", as the study's reason (no traceback).
      failure = py::str(e.type().attr("__name__")).cast<std::string>() + ": " + py::str(e.value()).cast<std::string>();
    }
    throw std::runtime_error(failure);
  }

 private:
  Prediction to_prediction(const py::object& out, const Target& target) const {
    Prediction pr;
    py::object posture = out;
    if (py::isinstance<py::dict>(out)) {
      const py::dict d = out.cast<py::dict>();
      for (const auto& [k, v] : d) {
        const std::string key = py::str(k).cast<std::string>();
        if (key != "posture" && key != "cost" && key != "status" && key != "reason")
          throw InputError("hypothesis '" + name_ + "' returned the unknown key '" + key +
                           "' (valid: posture, cost, status, reason)");
      }
      if (!d.contains("posture")) throw InputError("hypothesis '" + name_ + "' returned a dict without 'posture'");
      posture = d["posture"];
      if (d.contains("cost")) pr.cost = d["cost"].cast<double>();
      if (d.contains("status")) {
        const std::string s = d["status"].cast<std::string>();
        if (s == "ok") pr.status = PredictionStatus::kOk;
        else if (s == "warning") pr.status = PredictionStatus::kWarning;
        else if (s == "failed") pr.status = PredictionStatus::kFailed;
        else throw InputError("hypothesis '" + name_ + "' returned status '" + s + "' (valid: ok, warning, failed)");
      }
      if (d.contains("reason")) pr.reason = d["reason"].cast<std::string>();
    }
    pr.posture = joint_vector(posture, "posture");
    pr.delta_ps = pr.posture[0];  // the movement starts at neutral
    pr.pointing_error = angle_between(pointing_direction(pr.posture), target.direction);
    return pr;
  }

  std::string name_;
  py::handle predict_;  // kept alive by the registry's reference (registrations last until exit)
};

void register_python_hypothesis(const std::string& name, const std::string& description, const py::function& predict,
                                bool replace) {
  // The registry outlives the interpreter, so it holds a reference that is never released.
  PyObject* fn = predict.inc_ref().ptr();
  register_hypothesis(declared_hypothesis<NoOptions>(
                          name, description, NoOptions{},
                          [name, fn](const NoOptions&) { return std::make_unique<PythonHypothesis>(name, fn); }),
                      replace);
}

py::dict prediction_dict(const Prediction& pr) {
  py::dict d;
  d["delta_ps_deg"] = pr.delta_ps * kRadToDeg;
  d["posture"] = Eigen::Vector3d(pr.posture);
  d["cost"] = pr.cost;
  d["pointing_error_deg"] = pr.pointing_error * kRadToDeg;
  d["status"] = to_string(pr.status);
  d["reason"] = pr.reason;
  d["diagnostics"] = pr.diagnostics;
  if (pr.solver) {
    py::dict s;
    s["status"] = to_string(pr.solver->status);
    s["message"] = pr.solver->message;
    s["iterations"] = pr.solver->iterations;
    s["evaluations"] = pr.solver->evaluations;
    d["solver"] = s;
  } else {
    d["solver"] = py::none();
  }
  return d;
}

py::dict predict(const std::string& name, const py::object& params, const Target& target, const py::dict& options) {
  const Parameters p = parameters_argument(params);
  const toml::table table = toml_table_from_dict(options, "hypotheses." + name);
  TomlOptions o(&table, "<options>", "hypotheses." + name);
  const std::unique_ptr<Hypothesis> h = make_hypothesis(name, o);
  Prediction pr;
  {
    py::gil_scoped_release nogil;
    pr = predict_target(*h, p, target);
  }
  return prediction_dict(pr);
}

}  // namespace

void bind_hypotheses(py::module_& m) {
  m.def(
      "hypotheses",
      [] {
        py::dict d;
        for (const HypothesisInfo& h : registered_hypotheses()) d[py::str(h.name)] = h.description;
        return d;
      },
      R"(The registered hypotheses of the redundancy study, {name: one-line description}, sorted
by name (built-in ones and those registered from Python).)");
  m.def("predict", &predict, py::arg("name"), py::arg("params"), py::arg("target"), py::arg("options") = py::dict(),
        R"(One hypothesis's prediction for a movement from neutral to target, as a study records it.

name: a registered hypothesis; params: Parameters or a preset name; target: a Target;
options: the hypothesis's option table of a study config ([hypotheses.NAME]), as a dict.
Returns a dict: delta_ps_deg (the change in PS [deg]), posture (final alpha, beta, gamma
[rad]), cost (NaN when the hypothesis has none), pointing_error_deg, status ("ok", "warning",
"failed"), reason (why the status is not ok), diagnostics (solver numbers by name) and solver
(None, or how the solve behind the prediction ended: status, message, iterations, evaluations).)");
  m.def("register_hypothesis", &register_python_hypothesis, py::arg("name"), py::arg("description"),
        py::arg("predict"), py::arg("replace") = false,
        R"(Registers a hypothesis written in Python; it can then be named in any study config run from
Python (run_study) and in predict(), like a built-in one.

predict(params, target) -> the final posture (alpha, beta, gamma) [rad] of the movement from
neutral, or a dict with "posture" and optionally "cost", "status" ("ok", "warning", "failed")
and "reason". Delta-PS is the posture's alpha; the pointing error is computed from the
posture. An exception raised by predict is that target's failure, with the Python message as
its reason; the study completes. Python hypotheses run one target at a time (under the GIL).
A name already registered raises ValueError, unless replace=True and the earlier one was also
registered from Python.)");
}

}  // namespace wristlab::python
