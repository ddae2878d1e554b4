#include "wristlab/study/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "wristlab/io/csv.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/sensitivity.hpp"

namespace wristlab {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr FitQuantity kReportedQuantities[] = {FitQuantity::kAmplitude, FitQuantity::kFrequency,
                                               FitQuantity::kPhase, FitQuantity::kPeak};

// x - reference wrapped to [-180, 180) [deg].
double wrapped_difference_deg(double x, double reference) {
  double d = std::fmod(x - reference + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

// Three significant digits, or "-" for a value that is not finite.
std::string sig(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// |e| descending, undefined last; ties keep the config's parameter order.
bool ranks_before(double a, double b) {
  if (!std::isfinite(b)) return std::isfinite(a);
  if (!std::isfinite(a)) return false;
  return std::abs(a) > std::abs(b);
}

// The parameters of one hypothesis, ranked by |elasticity| of quantity q.
std::vector<const ElasticityRow*> ranking(const SensitivityResult& s, const std::string& hypothesis, FitQuantity q) {
  std::vector<const ElasticityRow*> out;
  for (const ElasticityRow& r : s.rows)
    if (r.hypothesis == hypothesis && r.quantity == q) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(),
                   [](const ElasticityRow* a, const ElasticityRow* b) { return ranks_before(a->elasticity, b->elasticity); });
  return out;
}

const ElasticityRow* find_row(const SensitivityResult& s, const std::string& h, const std::string& p, FitQuantity q) {
  for (const ElasticityRow& r : s.rows)
    if (r.hypothesis == h && r.parameter == p && r.quantity == q) return &r;
  return nullptr;
}

double data_quantity(const EstimateTarget& t, FitQuantity q) {
  switch (q) {
    case FitQuantity::kFrequency: return t.frequency_cycles_per_rev;
    case FitQuantity::kPhase: return t.phase_deg;
    case FitQuantity::kAmplitude:
    case FitQuantity::kPeak: return t.amplitude_deg;
  }
  return kNaN;
}

double scale_of(const EstimateSpec& s, FitQuantity q) {
  switch (q) {
    case FitQuantity::kFrequency: return s.frequency_scale_cycles_per_rev;
    case FitQuantity::kPhase: return s.phase_scale_deg;
    case FitQuantity::kAmplitude:
    case FitQuantity::kPeak: return s.amplitude_scale_deg;
  }
  return kNaN;
}

std::string quantity_list(const std::vector<FitQuantity>& qs) {
  std::string s;
  for (FitQuantity q : qs) s += (s.empty() ? "" : ", ") + std::string(to_string(q));
  return s;
}

}  // namespace

double fit_quantity(const HypothesisResult& h, FitQuantity q) {
  if (q == FitQuantity::kPeak) return h.peak_abs_delta_ps_deg;
  if (!h.fit.ok()) return kNaN;
  switch (q) {
    case FitQuantity::kAmplitude: return h.fit.amplitude;
    case FitQuantity::kFrequency: return h.fit.frequency;
    case FitQuantity::kPhase: return h.fit.phase * kRadToDeg;
    case FitQuantity::kPeak: break;
  }
  return kNaN;
}

SensitivityResult compute_sensitivity(const StudyConfig& c, const StudyResult& r) {
  SensitivityResult out;
  if (!c.sensitivity) return out;
  const SensitivitySpec& s = *c.sensitivity;
  out.relative_step = s.options.relative_step;
  for (std::size_t h = 0; h < c.hypotheses.size(); ++h) {
    const HypothesisResult& base = r.points.at(0).hypotheses.at(h);
    for (std::size_t k = 0; k < s.parameters.size(); ++k) {
      const HypothesisResult& up = r.points.at(sensitivity_point(k, true)).hypotheses.at(h);
      const HypothesisResult& down = r.points.at(sensitivity_point(k, false)).hypotheses.at(h);
      for (FitQuantity q : s.quantities) {
        ElasticityRow row{c.hypotheses[h].name, s.parameters[k], q, fit_quantity(base, q), fit_quantity(up, q),
                          fit_quantity(down, q), kNaN};
        if (q == FitQuantity::kPhase) {  // the same branch of the angle as the base
          row.up = row.base + wrapped_difference_deg(row.up, row.base);
          row.down = row.base + wrapped_difference_deg(row.down, row.base);
        }
        row.elasticity = central_elasticity(row.base, row.up, row.down, s.options.relative_step);
        out.rows.push_back(std::move(row));
      }
    }
  }
  return out;
}

double estimate_misfit(const EstimateSpec& spec, const EstimateTarget& data, const HypothesisResult& curve) {
  double sum = 0.0;
  for (FitQuantity q : spec.quantities) {
    const double model = fit_quantity(curve, q);
    if (!std::isfinite(model)) return std::numeric_limits<double>::infinity();
    const double d = q == FitQuantity::kPhase ? wrapped_difference_deg(model, data.phase_deg)
                                              : model - data_quantity(data, q);
    const double z = d / scale_of(spec, q);
    sum += z * z;
  }
  return sum;
}

EstimateResult run_estimate(const StudyConfig& c, int threads) {
  EstimateResult out;
  if (!c.estimate) return out;
  const auto t0 = std::chrono::steady_clock::now();
  const EstimateSpec& spec = *c.estimate;
  // A one-point study of the one hypothesis; each evaluation sets its parameters.
  StudyConfig one = c;
  one.hypotheses = {c.hypotheses.at(spec.hypothesis_index)};
  one.sweep = {c.sweep.at(0)};
  one.sensitivity.reset();
  one.estimate.reset();
  const Parameters base = c.sweep.at(0).parameters;
  auto curve = [&](const Parameters& p) {
    one.sweep[0].parameters = p;
    StudyRunOptions ro;
    ro.threads = threads;
    ++out.studies;
    return run_study(one, ro).points.at(0).hypotheses.at(0);
  };
  for (const EstimateTarget& target : spec.targets) {
    EstimateOutcome o;
    o.target = target;
    o.fit = fit_parameters([&](const Parameters& p) { return estimate_misfit(spec, target, curve(p)); }, base,
                           spec.parameters, spec.options);
    const HypothesisResult best = curve(o.fit.parameters);
    for (FitQuantity q : kReportedQuantities) o.model_at_best.push_back(fit_quantity(best, q));
    out.outcomes.push_back(std::move(o));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

StudyAnalyses analyse_study(const StudyConfig& c, const StudyResult& r, int threads) {
  StudyAnalyses a;
  if (c.sensitivity) a.sensitivity = compute_sensitivity(c, r);
  if (c.estimate) a.estimate = run_estimate(c, threads);
  return a;
}

std::string elasticities_csv(const SensitivityResult& s) {
  std::ostringstream os;
  os << "hypothesis,parameter,quantity,elasticity\n";
  for (const ElasticityRow& r : s.rows)
    os << csv_field(r.hypothesis) << ',' << r.parameter << ',' << to_string(r.quantity) << ','
       << format_number(r.elasticity) << '\n';
  return os.str();
}

std::string estimate_csv(const StudyConfig& c, const EstimateResult& e) {
  std::ostringstream os;
  os << "target,parameter,initial,lower,upper,best,misfit,initial_misfit,evaluations,converged,message\n";
  for (const EstimateOutcome& o : e.outcomes)
    for (std::size_t i = 0; i < c.estimate->parameters.size(); ++i) {
      const FittedParameter& f = c.estimate->parameters[i];
      os << csv_field(o.target.label) << ',' << f.key << ',' << format_number(f.initial) << ',' << format_number(f.lower)
         << ',' << format_number(f.upper) << ',' << format_number(o.fit.best.at(i)) << ',' << format_number(o.fit.misfit) << ','
         << format_number(o.fit.initial_misfit) << ',' << o.fit.evaluations << ',' << (o.fit.converged ? "true" : "false")
         << ',' << csv_field(o.fit.message) << '\n';
    }
  return os.str();
}

nlohmann::json sensitivity_json(const StudyConfig& c, const SensitivityResult& s) {
  using nlohmann::json;
  const SensitivitySpec& spec = *c.sensitivity;
  json quantities = json::array();
  for (FitQuantity q : spec.quantities) quantities.push_back(to_string(q));
  json rows = json::array();
  for (const ElasticityRow& r : s.rows)
    rows.push_back({{"hypothesis", r.hypothesis},
                    {"parameter", r.parameter},
                    {"quantity", to_string(r.quantity)},
                    {"base", json_number(r.base)},
                    {"up", json_number(r.up)},
                    {"down", json_number(r.down)},
                    {"elasticity", json_number(r.elasticity)}});
  json rank = json::object();
  for (const HypothesisRun& h : c.hypotheses) {
    json per = json::object();
    for (FitQuantity q : spec.quantities) {
      json list = json::array();
      for (const ElasticityRow* r : ranking(s, h.name, q))
        list.push_back({{"parameter", r->parameter}, {"elasticity", json_number(r->elasticity)}});
      per[to_string(q)] = list;
    }
    rank[h.name] = per;
  }
  json points = json::array();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    points.push_back({{"parameter", spec.parameters[k]},
                      {"up_point", sensitivity_point(k, true)},
                      {"down_point", sensitivity_point(k, false)}});
  return {{"relative_step", s.relative_step}, {"parameters", spec.parameters}, {"quantities", quantities},
          {"units", {{"amplitude", "deg"}, {"frequency", "cycles/rev"}, {"phase", "deg"}, {"peak", "deg"}}},
          {"base_point", 0},    {"points", points},
          {"elasticities", rows}, {"ranking", rank}};
}

nlohmann::json estimate_json(const StudyConfig& c, const EstimateResult& e) {
  using nlohmann::json;
  const EstimateSpec& spec = *c.estimate;
  json params = json::array();
  for (const FittedParameter& f : spec.parameters)
    params.push_back({{"key", f.key}, {"initial", f.initial}, {"lower", f.lower}, {"upper", f.upper}});
  json quantities = json::array();
  for (FitQuantity q : spec.quantities) quantities.push_back(to_string(q));
  json results = json::array();
  for (const EstimateOutcome& o : e.outcomes) {
    json best = json::object();
    for (std::size_t i = 0; i < spec.parameters.size(); ++i) best[spec.parameters[i].key] = o.fit.best.at(i);
    json profiles = json::array();
    for (const MisfitProfile& p : o.fit.profiles) {
      json m = json::array();
      for (double v : p.misfit) m.push_back(json_number(v));
      profiles.push_back({{"key", p.key}, {"values", p.values}, {"misfit", m}});
    }
    results.push_back({{"target",
                        {{"label", o.target.label},
                         {"amplitude_deg", o.target.amplitude_deg},
                         {"frequency_cycles_per_rev", o.target.frequency_cycles_per_rev},
                         {"phase_deg", o.target.phase_deg}}},
                       {"best", best},
                       {"misfit", json_number(o.fit.misfit)},
                       {"initial_misfit", json_number(o.fit.initial_misfit)},
                       {"evaluations", o.fit.evaluations},
                       {"converged", o.fit.converged},
                       {"message", o.fit.message},
                       {"model_at_best",
                        {{"amplitude_deg", json_number(o.model_at_best.at(0))},
                         {"frequency_cycles_per_rev", json_number(o.model_at_best.at(1))},
                         {"phase_deg", json_number(o.model_at_best.at(2))},
                         {"peak_abs_delta_ps_deg", json_number(o.model_at_best.at(3))}}},
                       {"profiles", profiles}});
  }
  return {{"hypothesis", spec.hypothesis},
          {"against", to_string(spec.against)},
          {"parameters", params},
          {"quantities", quantities},
          {"scales",
           {{"amplitude_deg", spec.amplitude_scale_deg},
            {"frequency_cycles_per_rev", spec.frequency_scale_cycles_per_rev},
            {"phase_deg", spec.phase_scale_deg}}},
          {"options",
           {{"relative_tolerance", spec.options.relative_tolerance},
            {"max_evaluations", spec.options.max_evaluations},
            {"profile_points", spec.options.profile_points},
            {"profile_relative_halfwidth", spec.options.profile_relative_halfwidth}}},
          {"results", results},
          {"studies", e.studies}};
}

std::string sensitivity_markdown(const StudyConfig& c, const SensitivityResult& s) {
  const SensitivitySpec& spec = *c.sensitivity;
  std::ostringstream os;
  os << "## Local sensitivity\n\n"
     << "Elasticity (dq / q) / (dp / p): the percent change of a fit quantity q per percent change of a "
        "parameter p, by central differences of the whole study at p (1 +- h), h = "
     << sig(s.relative_step) << " (sweep points 1 to " << 2 * spec.parameters.size()
     << "). Phase is C in degrees (its elasticity depends on the phase origin); peak is peak |dPS|. "
        "All values: `elasticities.csv`; plot: `tornado_<hypothesis>.png`.\n\n";
  for (const HypothesisRun& h : c.hypotheses) {
    const FitQuantity first = spec.quantities.front();
    os << "### `" << h.name << "`, ranked by |elasticity| of " << to_string(first) << "\n\n| Rank | Parameter |";
    for (FitQuantity q : spec.quantities) os << ' ' << to_string(q) << " |";
    os << "\n|--:|---|";
    for (std::size_t k = 0; k < spec.quantities.size(); ++k) os << "--:|";
    os << '\n';
    int rank = 0;
    for (const ElasticityRow* r : ranking(s, h.name, first)) {
      os << "| " << ++rank << " | " << r->parameter << " |";
      for (FitQuantity q : spec.quantities) {
        const ElasticityRow* x = find_row(s, h.name, r->parameter, q);
        os << ' ' << (x ? sig(x->elasticity) : "-") << " |";
      }
      os << '\n';
    }
    os << '\n';
  }
  return os.str();
}

std::string estimate_markdown(const StudyConfig& c, const EstimateResult& e) {
  const EstimateSpec& spec = *c.estimate;
  std::ostringstream os;
  os << "## Parameter estimate\n\n"
     << "`" << spec.hypothesis << "` against " << to_string(spec.against) << "; misfit = sum over "
     << quantity_list(spec.quantities) << " of ((model - data) / scale)^2 (phase difference wrapped), scales: A "
     << sig(spec.amplitude_scale_deg) << " deg, B " << sig(spec.frequency_scale_cycles_per_rev)
     << " cycles/rev, C " << sig(spec.phase_scale_deg) << " deg. NLopt "
     << (spec.parameters.size() >= 2 ? "BOBYQA" : "Subplex") << ", relative tolerance "
     << sig(spec.options.relative_tolerance) << "; " << e.studies << " one-point studies in " << fixed(e.seconds, 1)
     << " s. All values: `estimate.csv`; profiles: `estimate_profile.png`.\n\n| Data A / B / C |";
  for (const FittedParameter& f : spec.parameters) os << ' ' << f.key << " |";
  os << " misfit | initial misfit | evaluations | converged | model A / B / C / peak at best |\n|---|";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) os << "--:|";
  os << "--:|--:|--:|:-:|---|\n";
  for (const EstimateOutcome& o : e.outcomes) {
    os << "| " << o.target.label << ": " << fixed(o.target.amplitude_deg, 2) << " / "
       << fixed(o.target.frequency_cycles_per_rev, 3) << " / " << fixed(o.target.phase_deg, 0) << " |";
    for (double b : o.fit.best) os << ' ' << sig(b, 4) << " |";
    os << ' ' << sig(o.fit.misfit) << " | " << sig(o.fit.initial_misfit) << " | " << o.fit.evaluations << " | "
       << (o.fit.converged ? "yes" : "no (" + o.fit.message + ")") << " | " << fixed(o.model_at_best[0], 2) << " / "
       << fixed(o.model_at_best[1], 3) << " / " << fixed(o.model_at_best[2], 1) << " / " << fixed(o.model_at_best[3], 2)
       << " |\n";
  }
  os << '\n';
  if (e.outcomes.size() > 1) {
    os << "Over the " << e.outcomes.size() << " data sets:";
    for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
      double sum = 0, sq = 0;
      for (const EstimateOutcome& o : e.outcomes) sum += o.fit.best[i];
      const double mean = sum / e.outcomes.size();
      for (const EstimateOutcome& o : e.outcomes) sq += (o.fit.best[i] - mean) * (o.fit.best[i] - mean);
      os << (i ? ";" : "") << ' ' << spec.parameters[i].key << " = " << sig(mean, 4) << " +- "
         << sig(std::sqrt(sq / (e.outcomes.size() - 1)), 3) << " (mean +- SD)";
    }
    os << ". Profiles are in `summary.json` (`estimate.results[].profiles`).\n\n";
  } else if (!e.outcomes.empty()) {
    for (const MisfitProfile& p : e.outcomes[0].fit.profiles) {
      os << "Profile of the misfit along `" << p.key << "` (the others at their best):\n\n| " << p.key
         << " | misfit |\n|--:|--:|\n";
      for (std::size_t k = 0; k < p.values.size(); ++k) os << "| " << sig(p.values[k], 4) << " | " << sig(p.misfit[k]) << " |\n";
      os << '\n';
    }
  }
  return os.str();
}

}  // namespace wristlab
