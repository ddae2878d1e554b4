#include "wristlab/study/variability_report.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "wristlab/io/csv.hpp"
#include "wristlab/study/report.hpp"

namespace wristlab {
namespace {

void append_values(std::string& out, const UcmSums& s) {
  const UcmValues v = ucm_values(s);
  for (const double x : {v.v_ucm, v.v_ort, v.v_tot, v.dv, v.dvz}) {
    out += ',';
    append_number(out, x);
  }
}

std::string trials_field(double dof, int ddof) { return std::to_string(static_cast<long>(std::lround(dof + ddof))); }

std::string fixed_or_dash(double v, int digits) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits).ptr);
}

std::string scientific(double v) {
  if (!std::isfinite(v)) return fixed_or_dash(v, 0);
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, 2).ptr);
}

}  // namespace

std::string variability_csv(const StudyConfig& c, const StudyResult& r) {
  std::string out = kVariabilityColumns;
  out += '\n';
  if (!c.trials) return out;
  const int ddof = c.trials->ucm.ddof;
  for (std::size_t p = 0; p < r.points.size(); ++p)
    for (const HypothesisResult& h : r.points[p].hypotheses) {
      if (!h.variability) continue;
      const HypothesisVariability& v = *h.variability;
      const std::string head = std::to_string(p) + ',' + csv_field(h.name) + ',';
      const auto rows = [&](const std::string& angle, const std::vector<double>& time, const std::vector<UcmSums>& s) {
        for (std::size_t k = 0; k < s.size(); ++k) {
          out += head + angle + ',';
          append_number(out, time[k]);
          out += ',' + trials_field(s[k].dof, ddof);
          append_values(out, s[k]);
          out += '\n';
        }
      };
      for (std::size_t k = 0; k < v.targets.size(); ++k) {
        std::string angle;
        append_number(angle, v.angle_deg[k]);
        rows(angle, v.targets[k].time, v.targets[k].series);
      }
      rows("pooled", v.pooled.time, v.pooled.series);
    }
  return out;
}

std::string variability_end_csv(const StudyConfig& c, const StudyResult& r) {
  std::string out = kVariabilityEndColumns;
  out += '\n';
  if (!c.trials) return out;
  const int ddof = c.trials->ucm.ddof;
  for (std::size_t p = 0; p < r.points.size(); ++p)
    for (const HypothesisResult& h : r.points[p].hypotheses) {
      if (!h.variability) continue;
      const HypothesisVariability& v = *h.variability;
      const auto row = [&](const std::string& angle, const UcmSums& s, const ConfidenceInterval& ci) {
        out += std::to_string(p) + ',' + csv_field(h.name) + ',' + angle + ',' + trials_field(s.dof, ddof);
        append_values(out, s);
        for (const double x : {ci.low, ci.high}) {
          out += ',';
          append_number(out, x);
        }
        out += '\n';
      };
      for (std::size_t k = 0; k < v.targets.size(); ++k) {
        std::string angle;
        append_number(angle, v.angle_deg[k]);
        row(angle, v.targets[k].end, v.targets[k].dv_end_ci);
      }
      row("pooled", v.pooled.end, v.pooled.dv_end_ci);
    }
  return out;
}

nlohmann::json variability_json(const StudyConfig& c, const StudyResult& r) {
  using nlohmann::json;
  json points = json::array();
  for (const PointResult& p : r.points) {
    json hyps = json::object();
    for (const HypothesisResult& h : p.hypotheses) {
      if (!h.variability) continue;
      const HypothesisVariability& v = *h.variability;
      const UcmValues e = ucm_values(v.pooled.end);
      json dv_end = json::array();
      for (const TargetUcm& t : v.targets) dv_end.push_back(json_number(ucm_values(t.end).dv));
      // The pooled analysis at every normalised time (per target: variability.csv).
      json series = {{"time", v.pooled.time}, {"v_ucm", json::array()}, {"v_ort", json::array()},
                     {"v_tot", json::array()}, {"dv", json::array()}, {"dvz", json::array()}};
      for (const UcmSums& s : v.pooled.series) {
        const UcmValues u = ucm_values(s);
        series["v_ucm"].push_back(json_number(u.v_ucm));
        series["v_ort"].push_back(json_number(u.v_ort));
        series["v_tot"].push_back(json_number(u.v_tot));
        series["dv"].push_back(json_number(u.dv));
        series["dvz"].push_back(json_number(u.dvz));
      }
      hyps[h.name] = {{"targets", v.targets.size()},
                      {"pooled_end",
                       {{"v_ucm", json_number(e.v_ucm)}, {"v_ort", json_number(e.v_ort)}, {"v_tot", json_number(e.v_tot)},
                        {"dv", json_number(e.dv)}, {"dvz", json_number(e.dvz)},
                        {"dv_ci", {json_number(v.pooled.dv_end_ci.low), json_number(v.pooled.dv_end_ci.high)}}}},
                      {"target_angle_deg", v.angle_deg},
                      {"dv_end", dv_end},
                      {"pooled_series", series}};
    }
    points.push_back(hyps);
  }
  return {{"trials_per_target", c.trials ? c.trials->count : 0},
          {"task", "screen coordinates (Eq. 3-1/3-2) of the pointing direction"},
          {"points", points}};
}

std::string variability_markdown(const StudyConfig& c, const StudyResult& r) {
  if (!c.trials || r.points.empty()) return "";
  const TrialOptions& t = *c.trials;
  std::ostringstream os;
  os << "## Variability: uncontrolled-manifold analysis\n\n"
     << t.count << " trials per target, open-loop motor noise unless the hypothesis makes its own trials: c_sdn = "
     << t.noise.c_sdn << ", sigma =";
  for (const double s : t.noise.sigma_nm) os << ' ' << s;
  os << " N m, held over " << t.noise.noise_dt_s * 1e3 << " ms; seed " << t.seed
     << ". Task variable: the screen coordinates of the pointing direction; joint angles in rad; variances per "
        "degree of freedom of each subspace, dividing by N"
     << (t.ucm.ddof ? " - 1" : "") << " (docs/variability.md). dV > 0: more variance along the manifold than across "
        "it (dVz = 0 at dV = 0.75). Pooled: sums of squares added over targets. Bootstrap "
     << static_cast<int>(std::lround(t.ucm.confidence * 100)) << " % CI over trials (" << t.ucm.bootstrap
     << " resamples).\n\n";
  const std::size_t shown = c.sensitivity ? 1 : r.points.size();
  for (std::size_t p = 0; p < shown; ++p) {
    if (shown > 1) os << "### Sweep point " << p << ": " << c.sweep[p].label() << "\n\n";
    os << "At the movement's end, pooled over targets:\n\n"
       << "| Hypothesis | targets | V_UCM [rad^2] | V_ORT [rad^2] | dV | dV CI | dVz | targets with dV > 0 |\n"
       << "|---|--:|--:|--:|--:|:-:|--:|--:|\n";
    for (const HypothesisResult& h : r.points[p].hypotheses) {
      if (!h.variability) continue;
      const HypothesisVariability& v = *h.variability;
      const UcmValues e = ucm_values(v.pooled.end);
      int positive = 0;
      for (const TargetUcm& tu : v.targets) positive += ucm_values(tu.end).dv > 0.0;
      os << "| `" << h.name << "` | " << v.targets.size() << " | " << scientific(e.v_ucm) << " | " << scientific(e.v_ort)
         << " | " << fixed_or_dash(e.dv, 3) << " | [" << fixed_or_dash(v.pooled.dv_end_ci.low, 3) << ", "
         << fixed_or_dash(v.pooled.dv_end_ci.high, 3) << "] | " << fixed_or_dash(e.dvz, 3) << " | " << positive << " |\n";
    }
    // dV at the end against target angle, at up to 12 evenly spaced targets (all in variability-end.csv).
    const HypothesisResult* first = nullptr;
    for (const HypothesisResult& h : r.points[p].hypotheses)
      if (h.variability && !h.variability->targets.empty()) {
        first = &h;
        break;
      }
    if (first) {
      const std::vector<double>& angles = first->variability->angle_deg;
      const std::size_t step = std::max<std::size_t>(1, (angles.size() + 11) / 12);
      os << "\ndV at the end against target angle (every " << step << (step == 1 ? "st" : "th")
         << " target; all in variability-end.csv):\n\n| Hypothesis |";
      for (std::size_t k = 0; k < angles.size(); k += step) os << ' ' << fixed_or_dash(angles[k], 0) << " |";
      os << "\n|---|";
      for (std::size_t k = 0; k < angles.size(); k += step) os << "--:|";
      os << '\n';
      for (const HypothesisResult& h : r.points[p].hypotheses) {
        if (!h.variability) continue;
        os << "| `" << h.name << "` |";
        for (std::size_t k = 0; k < angles.size(); k += step) {
          // The same target angle in this hypothesis's list (targets without trials are left out).
          std::string cell = "-";
          for (std::size_t j = 0; j < h.variability->angle_deg.size(); ++j)
            if (h.variability->angle_deg[j] == angles[k]) cell = fixed_or_dash(ucm_values(h.variability->targets[j].end).dv, 2);
          os << ' ' << cell << " |";
        }
        os << '\n';
      }
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace wristlab
