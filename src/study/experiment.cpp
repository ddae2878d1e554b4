#include "wristlab/study/experiment.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"

namespace wristlab {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

FitStatistic statistic(const std::vector<SubjectFit>& rows, double SubjectFit::*field) {
  FitStatistic s;
  const double n = static_cast<double>(rows.size());
  for (const SubjectFit& r : rows) s.mean += r.*field / n;
  double ss = 0.0;
  for (const SubjectFit& r : rows) ss += (r.*field - s.mean) * (r.*field - s.mean);
  s.sd = std::sqrt(ss / (n - 1.0));
  return s;
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace

ExperimentalFits read_experimental_fits(std::istream& in, const std::string& source) {
  const CsvTable t = read_csv(in, source);
  // Columns: the four of Table 3-1 are required, residual is optional, nothing else is allowed.
  const std::vector<std::string> known = {"subject", "amplitude_deg", "frequency_cycles_per_rev",
                                          "phase_deg", "residual"};
  for (const std::string& h : t.header) {
    if (std::find(known.begin(), known.end(), h) == known.end())
      throw InputError(source + ": unknown column '" + h +
                       "' (valid: subject, amplitude_deg, frequency_cycles_per_rev, phase_deg, "
                       "residual)");
  }
  const std::size_t cs = t.column("subject"), ca = t.column("amplitude_deg"),
                    cf = t.column("frequency_cycles_per_rev"), cp = t.column("phase_deg");
  const std::size_t cr = t.find_column("residual");

  ExperimentalFits out;
  out.source = source;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    SubjectFit f;
    f.subject = t.rows[r][cs];
    if (f.subject.empty()) throw InputError(t.where(r, cs) + ": empty subject label");
    f.amplitude_deg = t.number(r, ca);
    f.frequency_cycles_per_rev = t.number(r, cf);
    f.phase_deg = t.number(r, cp);
    f.residual = cr == std::string::npos ? std::numeric_limits<double>::quiet_NaN() : t.number(r, cr);
    const std::string label = lower(f.subject);
    const bool is_mean = label == "mean";
    const bool is_sd = label == "sd" || label == "standard deviation";
    // Ranges: a mean row obeys the subject rules; an SD row only needs non-negative entries.
    if (f.amplitude_deg < 0.0) throw InputError(t.where(r, ca) + ": amplitude must be >= 0");
    if (is_sd ? f.frequency_cycles_per_rev < 0.0 : !(f.frequency_cycles_per_rev > 0.0))
      throw InputError(t.where(r, cf) + (is_sd ? ": must be >= 0" : ": frequency must be > 0"));
    if (is_sd ? f.phase_deg < 0.0 : (f.phase_deg < 0.0 || f.phase_deg >= 360.0))
      throw InputError(t.where(r, cp) + (is_sd ? ": must be >= 0" : ": phase must be in [0, 360)"));
    if (cr != std::string::npos && f.residual < 0.0)
      throw InputError(t.where(r, cr) + ": residual must be >= 0");
    if (is_mean || is_sd) {
      std::optional<SubjectFit>& slot = is_mean ? out.listed_mean : out.listed_sd;
      if (slot) throw InputError(t.where(r, cs) + ": a second '" + f.subject + "' row");
      slot = f;
      continue;
    }
    for (const SubjectFit& other : out.subjects)
      if (other.subject == f.subject)
        throw InputError(t.where(r, cs) + ": subject '" + f.subject + "' appears twice");
    out.subjects.push_back(std::move(f));
  }
  if (out.subjects.size() < 2)
    throw InputError(source + ": " + std::to_string(out.subjects.size()) +
                     " subject rows; at least two are needed for a standard deviation");
  out.amplitude_deg = statistic(out.subjects, &SubjectFit::amplitude_deg);
  out.frequency_cycles_per_rev = statistic(out.subjects, &SubjectFit::frequency_cycles_per_rev);
  out.phase_deg = statistic(out.subjects, &SubjectFit::phase_deg);
  return out;
}

ExperimentalFits load_experimental_fits(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open experimental fits file");
  return read_experimental_fits(f, path);
}

std::string ComparisonOptions::validate() const {
  std::ostringstream os;
  if (!(frequency_sd_factor > 0.0 && frequency_sd_factor <= 10.0))
    os << "frequency_sd_factor = " << frequency_sd_factor << " must be in (0, 10]";
  else if (!(amplitude_ratio >= 1.0 && amplitude_ratio <= 100.0))
    os << "amplitude_ratio = " << amplitude_ratio << " must be in [1, 100]";
  else if (!(phase_sd_factor > 0.0 && phase_sd_factor <= 10.0))
    os << "phase_sd_factor = " << phase_sd_factor << " must be in (0, 10]";
  else if (!(phase_min_r_squared >= 0.0 && phase_min_r_squared <= 1.0))
    os << "phase_min_r_squared = " << phase_min_r_squared << " must be in [0, 1]";
  return os.str();
}

Verdict compare_with_experiment(const SineFit& fit, double peak_abs_deg,
                                const ExperimentalFits& e, const ComparisonOptions& o) {
  Verdict v;
  if (!fit.ok()) {
    v.frequency_reason = v.amplitude_reason = v.phase_reason = "no fit: " + fit.message;
    return v;
  }
  // Frequency: the fitted B within k SD of the subjects' mean B.
  const double f_lo = e.frequency_cycles_per_rev.mean - o.frequency_sd_factor * e.frequency_cycles_per_rev.sd;
  const double f_hi = e.frequency_cycles_per_rev.mean + o.frequency_sd_factor * e.frequency_cycles_per_rev.sd;
  v.frequency = fit.frequency >= f_lo && fit.frequency <= f_hi;
  v.frequency_reason = "B = " + fixed(fit.frequency, 3) + (v.frequency ? " in " : " outside ") + "[" +
                       fixed(f_lo, 3) + ", " + fixed(f_hi, 3) + "] cycles/rev";
  // Amplitude: the peak |Delta-PS| (Section 3.2.3) within a factor of the mean subject amplitude.
  const double a_lo = e.amplitude_deg.mean / o.amplitude_ratio;
  const double a_hi = e.amplitude_deg.mean * o.amplitude_ratio;
  v.amplitude = peak_abs_deg >= a_lo && peak_abs_deg <= a_hi;
  v.amplitude_reason = "peak |dPS| = " + fixed(peak_abs_deg, 2) + (v.amplitude ? " in " : " outside ") +
                       "[" + fixed(a_lo, 2) + ", " + fixed(a_hi, 2) + "] deg";
  // Phase: only for a sinusoid of the matching frequency, then within k SD of the mean phase.
  const double c_deg = fit.phase * kRadToDeg;
  const double dc = std::remainder(c_deg - e.phase_deg.mean, 360.0);
  const double c_tol = o.phase_sd_factor * e.phase_deg.sd;
  if (fit.r_squared < o.phase_min_r_squared) {
    v.phase_reason = "not sinusoidal: R^2 = " + fixed(fit.r_squared, 3) + " < " +
                     fixed(o.phase_min_r_squared, 2);
  } else if (!v.frequency) {
    v.phase_reason = "frequency differs, phases not comparable";
  } else {
    v.phase = std::abs(dc) <= c_tol;
    v.phase_reason = "C = " + fixed(c_deg, 1) + ", " + fixed(std::abs(dc), 1) + " deg from " +
                     fixed(e.phase_deg.mean, 1) + (v.phase ? " <= " : " > ") + fixed(c_tol, 1);
  }
  return v;
}

ThesisReference load_thesis_reference(const std::string& path) {
  const toml::table root = parse_toml_file(path, "thesis reference file");
  constexpr double kBig = 1e6;
  ThesisReference ref;
  ref.source = path;
  TomlOptions top(&root, path, "");
  ref.citation = top.string("citation", "");
  if (const toml::table* hyps = top.table("hypotheses")) {
    for (const auto& [key, node] : *hyps) {
      const std::string name(key.str());
      if (!node.is_table())
        throw InputError(toml_location(path, node) + ": key 'hypotheses." + name + "' must be a table");
      TomlOptions h(node.as_table(), path, "hypotheses." + name);
      ThesisHypothesis t;
      t.label = h.string("label", name);
      TomlOptions marks(h.table("table_3_2"), path, "hypotheses." + name + ".table_3_2");
      t.frequency = marks.boolean("frequency", false);
      t.amplitude = marks.boolean("amplitude", false);
      t.phase = marks.boolean("phase", false);
      marks.finish();
      if (h.has("amplitude_deg")) t.amplitude_deg = h.number("amplitude_deg", 0.0, 0.0, kBig);
      if (h.has("frequency_cycles_per_rev"))
        t.frequency_cycles_per_rev = h.number("frequency_cycles_per_rev", 0.0, 0.0, kBig);
      if (h.has("phase_deg")) t.phase_deg = h.number("phase_deg", 0.0, 0.0, 360.0);
      t.note = h.string("note", "");
      h.finish();
      ref.hypotheses[name] = std::move(t);
    }
  }
  if (const toml::table* numbers = top.table("numbers")) {
    for (const auto& [key, node] : *numbers) {
      const std::string name(key.str());
      if (!node.is_table())
        throw InputError(toml_location(path, node) + ": key 'numbers." + name +
                         "' must be a table { value = ..., note = \"...\" }");
      TomlOptions n(node.as_table(), path, "numbers." + name);
      if (!n.has("value")) throw InputError(n.where("value") + " is missing");
      ref.numbers[name] = n.number("value", 0.0, -kBig, kBig);
      ref.number_notes[name] = n.string("note", "");
      n.finish();
    }
  }
  top.finish();
  return ref;
}

std::string render_verdict_table(const std::vector<VerdictRow>& rows) {
  bool with_thesis = false;
  for (const VerdictRow& r : rows) with_thesis = with_thesis || r.thesis;
  const auto mark = [](bool b) { return b ? "X" : "-"; };
  std::ostringstream os;
  if (with_thesis) {
    os << "| Hypothesis | Frequency | Amplitude | Phase | Thesis (F A P) | Agrees |\n"
       << "|---|:-:|:-:|:-:|:-:|:-:|\n";
  } else {
    os << "| Hypothesis | Frequency | Amplitude | Phase |\n|---|:-:|:-:|:-:|\n";
  }
  for (const VerdictRow& r : rows) {
    const Verdict& v = r.verdict;
    os << "| " << (r.thesis ? r.thesis->label + " (`" + r.hypothesis + "`)" : "`" + r.hypothesis + "`")
       << (r.note.empty() ? "" : " (" + r.note + ")") << " | " << mark(v.frequency) << " | " << mark(v.amplitude) << " | " << mark(v.phase) << " |";
    if (with_thesis) {
      if (r.thesis) {
        const ThesisHypothesis& t = *r.thesis;
        std::string differs;
        if (t.frequency != v.frequency) differs += " frequency";
        if (t.amplitude != v.amplitude) differs += " amplitude";
        if (t.phase != v.phase) differs += " phase";
        os << ' ' << mark(t.frequency) << ' ' << mark(t.amplitude) << ' ' << mark(t.phase) << " | "
           << (differs.empty() ? "yes" : "no:" + differs) << " |";
      } else {
        os << " (not in the thesis) | |";
      }
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace wristlab
