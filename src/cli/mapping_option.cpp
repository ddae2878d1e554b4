#include "mapping_option.hpp"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "wristlab/common/error.hpp"
#include "wristlab/recordings/recording.hpp"

namespace wristlab::cli {
namespace {

// "alpha=pro_sup_r,beta=wrist_flex_r" as (key, value) pairs, each key one of `keys`, once.
std::vector<std::pair<std::string, std::string>> key_values(const std::string& text, const std::string& flag,
                                                            const std::vector<std::string>& keys) {
  std::string allowed;
  for (const std::string& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError(flag + " " + text + ": '" + item + "' is not NAME=VALUE (NAME: " + allowed + ")");
    const std::string key = item.substr(0, eq);
    bool known = false;
    for (const std::string& k : keys) known = known || k == key;
    if (!known) throw InputError(flag + ": '" + key + "' is not one of " + allowed);
    for (const auto& [k, v] : out)
      if (k == key) throw InputError(flag + ": '" + key + "' is given twice");
    out.emplace_back(key, item.substr(eq + 1));
    start = end + 1;
  }
  return out;
}

double number_of(const std::string& flag, const std::string& key, const std::string& text) {
  double v = 0.0;
  if (!parse_number(text, v)) throw InputError(flag + ": " + key + "=" + text + " is not a finite number");
  return v;
}

// The member of a per-joint struct for "alpha", "beta" or "gamma".
template <class S>
auto& joint_member(S& s, const std::string& key) {
  return key == "alpha" ? s.alpha : key == "beta" ? s.beta : s.gamma;
}

}  // namespace

void add_mapping_flags(CLI::App* sub, MappingFlags& f, bool resample) {
  sub->add_option("--columns", f.columns,
                  "the file's columns read as the model's: alpha=NAME,beta=NAME,gamma=NAME (and time=NAME; "
                  "docs/formats.md)");
  sub->add_option("--signs", f.signs, "per joint +1 or -1, e.g. beta=-1: the file's angle times this");
  sub->add_option("--offsets-deg", f.offsets_deg, "per joint, added after the sign, e.g. alpha=90 [deg]");
  sub->add_flag("--opensim-coordinates", f.opensim_coordinates,
                "read OpenSim's wrist coordinates as alpha, beta, gamma: pro_sup, flexion, deviation "
                "(wrist model, MoBL-ARMS), or with --side pro_sup_<side>, wrist_flex_<side>, wrist_dev_<side> "
                "(full-body models)");
  sub->add_option("--side", f.side, "with --opensim-coordinates: r | l, the arm of a full-body model");
  if (resample)
    sub->add_option("--resample-hz", f.resample_hz,
                    "resample onto a uniform grid at this rate (natural cubic spline) before the filters, "
                    "for files written at variable steps");
}

bool any_mapping_flag(const MappingFlags& f) {
  return !f.columns.empty() || !f.signs.empty() || !f.offsets_deg.empty() || !f.side.empty() ||
         f.opensim_coordinates || f.resample_hz.has_value();
}

ColumnMapping mapping_from_flags(const MappingFlags& f, ColumnMapping m) {
  if (!f.columns.empty()) {
    m.columns = {};
    for (const auto& [k, v] : key_values(f.columns, "--columns", {"time", "alpha", "beta", "gamma"}))
      (k == "time" ? m.columns.time : joint_member(m.columns, k)) = v;
  }
  if (!f.signs.empty())
    for (const auto& [k, v] : key_values(f.signs, "--signs", {"alpha", "beta", "gamma"}))
      joint_member(m.signs, k) = number_of("--signs", k, v);
  if (!f.offsets_deg.empty())
    for (const auto& [k, v] : key_values(f.offsets_deg, "--offsets-deg", {"alpha", "beta", "gamma"}))
      joint_member(m.offsets_deg, k) = number_of("--offsets-deg", k, v);
  if (f.opensim_coordinates) m.opensim_coordinates = true;
  if (!f.side.empty()) {
    const auto side = from_spelling<BodySide>(f.side);
    if (!side || *side == BodySide::kNone) throw InputError("--side " + f.side + ": r or l");
    if (!m.opensim_coordinates) throw InputError("--side " + f.side + " needs --opensim-coordinates");
    m.side = *side;
    m.opensim_model = OpenSimModel::kFullBody;  // the models with a side
  }
  if (const std::string problem = m.validate(); !problem.empty()) throw InputError("command line: " + problem);
  return m;
}

void apply_mapping_flags(const MappingFlags& f, RecordingOptions& o) {
  o.mapping = mapping_from_flags(f, o.mapping);
  if (f.resample_hz) {
    if (!(*f.resample_hz >= 0.0) || !std::isfinite(*f.resample_hz))
      throw InputError("--resample-hz " + format_double(*f.resample_hz) + ": a rate >= 0 Hz (0: no resampling)");
    o.resample_hz = *f.resample_hz;
  }
}

}  // namespace wristlab::cli
