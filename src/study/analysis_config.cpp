// The [sensitivity] and [estimate] tables of a study config (docs/study.md).
#include "analysis_config.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"

namespace wristlab {

const char* to_string(FitQuantity q) { return spelling(q).data(); }
const char* to_string(EstimateAgainst a) { return spelling(a).data(); }

std::vector<std::string> SensitivitySpec::default_parameters() {
  std::vector<std::string> names;
  for (const ParameterField& f : parameter_fields())
    if (f.name != "g") names.push_back(f.name);
  return names;
}

std::string SensitivitySpec::validate() const {
  if (parameters.empty()) return "parameters must not be empty";
  for (const std::string& p : parameters)
    if (!find_parameter_field(p)) {
      std::string names;
      for (const ParameterField& f : parameter_fields()) names += (names.empty() ? "" : ", ") + f.name;
      return "parameters: '" + p + "' is not a parameter (" + names + ")";
    }
  if (quantities.empty()) return "quantities must not be empty";
  return "";
}

namespace detail {
namespace {

std::string field_names(bool with_g) {
  std::string s;
  for (const ParameterField& f : parameter_fields())
    if (with_g || f.name != "g") s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

void refuse_with_sweep(const std::string& source, const toml::table& root, const char* key) {
  const toml::node* sweep = root.get("sweep");
  if (!sweep) return;
  throw InputError(toml_location(source, *root.get(key)) + ": key '" + key + "' cannot be combined with [sweep] (line " +
                   std::to_string(sweep->source().begin.line) + "): " +
                   (std::string(key) == "sensitivity"
                        ? "the sensitivity makes its own sweep points around [parameters]"
                        : "the estimate starts from [parameters], a sweep has no single base") +
                   "; put the two in separate configs");
}

void read_sensitivity(TomlOptions& top, const toml::table& root, StudyConfig& c) {
  const toml::table* table = top.table("sensitivity");
  if (!table) return;
  refuse_with_sweep(c.source, root, "sensitivity");
  TomlOptions t(table, c.source, "sensitivity");
  SensitivitySpec spec;
  read_options(t, spec);

  // The sweep: the base, then each parameter at p (1 + h) and p (1 - h), applied as a *_scale
  // factor on the base value (the arithmetic of elasticities() in sensitivity.hpp).
  const Parameters base = c.sweep.at(0).parameters;
  const double h = spec.options.relative_step;
  std::vector<SweepPoint> points{c.sweep.at(0)};
  for (const std::string& name : spec.parameters) {
    for (const double factor : {1.0 + h, 1.0 - h}) {
      SweepPoint p;
      p.overrides.emplace_back(name + "_scale", factor);
      p.parameters = base;
      apply_parameter_override(p.parameters, name + "_scale", factor);
      if (const std::string e = validate(p.parameters); !e.empty())
        throw InputError(t.where("parameters") + ": " + name + " scaled by " + to_string(SweepValue(factor)) +
                         " gives an invalid parameter set: " + e + " (use a smaller relative_step)");
      points.push_back(std::move(p));
    }
  }
  c.sweep = std::move(points);
  c.sensitivity = std::move(spec);
}

void read_estimate(TomlOptions& top, const toml::table& root, StudyConfig& c) {
  const toml::table* table = top.table("estimate");
  if (!table) return;
  refuse_with_sweep(c.source, root, "estimate");
  TomlOptions t(table, c.source, "estimate");
  EstimateSpec spec;
  const Parameters base = c.sweep.at(0).parameters;
  const ExperimentalFits& e = c.experiment;
  // The misfit scales default to the subjects' SDs of A, B and C.
  spec.amplitude_scale_deg = e.amplitude_deg.sd;
  spec.frequency_scale_cycles_per_rev = e.frequency_cycles_per_rev.sd;
  spec.phase_scale_deg = e.phase_deg.sd;
  for (const char* key : {"amplitude_scale_deg", "frequency_scale_cycles_per_rev", "phase_scale_deg"})
    if (!t.has(key) && !(std::string(key) == "amplitude_scale_deg"       ? e.amplitude_deg.sd > 0
                         : std::string(key) == "phase_scale_deg"         ? e.phase_deg.sd > 0
                                                                         : e.frequency_cycles_per_rev.sd > 0))
      throw InputError(t.where(key) + " is needed: the subjects' SD in " + e.source + " is 0");
  if (!t.has("hypothesis")) throw InputError(t.where("hypothesis") + " is missing (one of hypotheses.run)");
  OptionReader reader(t, "");
  spec.fields(reader);

  // The hypothesis: one of hypotheses.run.
  const auto h = std::find_if(c.hypotheses.begin(), c.hypotheses.end(),
                              [&](const HypothesisRun& r) { return r.name == spec.hypothesis; });
  if (h == c.hypotheses.end()) {
    std::string run;
    for (const HypothesisRun& r : c.hypotheses) run += (run.empty() ? "" : ", ") + r.name;
    throw InputError(t.where("hypothesis") + ": '" + spec.hypothesis + "' is not in hypotheses.run (" + run + ")");
  }
  spec.hypothesis_index = static_cast<std::size_t>(h - c.hypotheses.begin());

  // The parameters: [{key, initial, lower, upper}, ...].
  const toml::node* pn = t.node("parameters");
  const toml::array* arr = pn ? pn->as_array() : nullptr;
  if (!arr || arr->empty())
    throw InputError(t.where("parameters") + (pn ? " must be" : " is missing: it must be") +
                     " a non-empty array of tables {key, initial, lower, upper}");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& node = *arr->get(i);
    const std::string path = "estimate.parameters[" + std::to_string(i) + "]";
    const toml::table* pt = node.as_table();
    if (!pt) throw InputError(toml_location(c.source, node) + ": key '" + path + "' must be a table {key, initial, lower, upper}");
    TomlOptions o(pt, c.source, path);
    if (!o.has("key")) throw InputError(o.where("key") + " is missing (a parameter name or name_scale)");
    FittedParameter f;
    f.key = o.string("key", "");
    const bool is_scale = f.key.size() > 6 && f.key.ends_with("_scale");
    const ParameterField* field = find_parameter_field(is_scale ? f.key.substr(0, f.key.size() - 6) : f.key);
    if (!field)
      throw InputError(o.where("key") + ": unknown parameter '" + f.key + "' (a name of " + field_names(true) +
                       ", or one of them with _scale)");
    for (const FittedParameter& prev : spec.parameters)
      if (prev.key == f.key) throw InputError(o.where("key") + ": '" + f.key + "' is fitted twice");
    const double huge = 1e12;
    if (is_scale) {
      const FittedParameter d;
      f.lower = o.number("lower", d.lower, 0.0, huge);
      f.upper = o.number("upper", d.upper, 0.0, huge);
      f.initial = o.number("initial", d.initial, 0.0, huge);
    } else {
      if (!o.has("lower") || !o.has("upper"))
        throw InputError(o.where(o.has("lower") ? "upper" : "lower") +
                         " is missing (bounds of a parameter value have no default; a *_scale key has 0.1 and 10)");
      f.lower = o.number("lower", 0.0, -huge, huge);
      f.upper = o.number("upper", 0.0, -huge, huge);
      f.initial = o.number("initial", field->get(base), -huge, huge);
    }
    o.finish();
    if (!(f.lower < f.upper)) throw InputError(o.where("upper") + " must be above lower");
    if (f.initial < f.lower || f.initial > f.upper)
      throw InputError(o.where("initial") + " must lie within [lower, upper]");
    spec.parameters.push_back(f);
  }
  // The start and each bound (the others at their start) must be valid parameter sets.
  std::vector<double> start;
  for (const FittedParameter& f : spec.parameters) start.push_back(f.initial);
  for (std::size_t i = 0; i <= spec.parameters.size(); ++i) {
    for (const int side : {0, 1}) {
      std::vector<double> x = start;
      if (i < spec.parameters.size()) x[i] = side == 0 ? spec.parameters[i].lower : spec.parameters[i].upper;
      Parameters p = base;
      for (std::size_t k = 0; k < x.size(); ++k) apply_parameter_override(p, spec.parameters[k].key, x[k]);
      if (const std::string e = validate(p); !e.empty()) {
        const std::string key = i < spec.parameters.size() ? "estimate.parameters[" + std::to_string(i) + "]"
                                                           : "estimate.parameters";
        throw InputError(toml_location(c.source, i < spec.parameters.size() ? *arr->get(i) : *pn) + ": key '" +
                         key + "': " + (i < spec.parameters.size() ? (side ? "upper" : "lower") : "initial") +
                         " values give an invalid parameter set: " + e);
      }
    }
  }

  if (spec.quantities.empty()) throw InputError(t.where("quantities") + " must not be empty");

  switch (spec.against) {
    case EstimateAgainst::kMeanSubjectFit:
      spec.targets.push_back({"mean_subject_fit", e.amplitude_deg.mean, e.frequency_cycles_per_rev.mean, e.phase_deg.mean});
      break;
    case EstimateAgainst::kEachSubject:
      for (const SubjectFit& s : e.subjects)
        spec.targets.push_back({s.subject, s.amplitude_deg, s.frequency_cycles_per_rev, s.phase_deg});
      break;
    case EstimateAgainst::kMeanCurve: {
      const char* keys[] = {"experiment_mean_curve_amplitude_deg", "experiment_mean_curve_frequency_cycles_per_rev",
                            "experiment_mean_curve_phase_deg"};
      double v[3] = {0, 0, 0};
      const std::map<std::string, double>* numbers = c.thesis ? &c.thesis->numbers : nullptr;
      for (int k = 0; k < 3; ++k) {
        if (!numbers || !numbers->count(keys[k]))
          throw InputError(t.where("against") + ": 'mean_curve' needs the number '" + keys[k] +
                           "' in the thesis reference (comparison.thesis" +
                           (c.thesis ? " = " + c.thesis->source : std::string(" is \"none\"")) + ")");
        v[k] = numbers->at(keys[k]);
      }
      spec.targets.push_back({"mean_curve", v[0], v[1], v[2]});
      break;
    }
  }
  t.finish();
  c.estimate = std::move(spec);
}

}  // namespace

void read_study_analyses(TomlOptions& top, const toml::table& root, StudyConfig& c) {
  read_sensitivity(top, root, c);
  read_estimate(top, root, c);
}

void write_study_analyses_toml(const StudyConfig& c, toml::table& out) {
  if (c.sensitivity) out.insert("sensitivity", options_table(*c.sensitivity));
  if (const auto& e = c.estimate) {
    toml::table t = options_table(*e);
    toml::array params;
    for (const FittedParameter& f : e->parameters)
      params.push_back(toml::table{{"key", f.key}, {"initial", f.initial}, {"lower", f.lower}, {"upper", f.upper}});
    t.insert("parameters", params);
    out.insert("estimate", std::move(t));
  }
}

}  // namespace detail
}  // namespace wristlab
