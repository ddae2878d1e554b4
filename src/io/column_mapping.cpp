#include "wristlab/io/column_mapping.hpp"

#include <cmath>
#include <utility>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

constexpr const char* kJoints[3] = {"alpha", "beta", "gamma"};
// The derivatives a states table holds beside an angle, renamed with it.
constexpr const char* kDerivativeSuffixes[2] = {"_dot", "_ddot"};

std::string side_suffix(BodySide s) {
  return s == BodySide::kRight ? "_r" : s == BodySide::kLeft ? "_l" : "";
}

// The built-in names of an OpenSim model's coordinates for alpha, beta, gamma.
std::array<std::string, 3> opensim_names(OpenSimModel model, BodySide side) {
  if (model == OpenSimModel::kMobl) return {"pro_sup", "flexion", "deviation"};
  const std::string s = side_suffix(side);
  return {"pro_sup" + s, "wrist_flex" + s, "wrist_dev" + s};
}

std::array<double, 3> signs_of(const MappedSigns& s) { return {s.alpha, s.beta, s.gamma}; }
std::array<double, 3> offsets_of(const MappedOffsets& o) { return {o.alpha, o.beta, o.gamma}; }

std::string column_list(const std::vector<std::string>& header) {
  std::string s;
  for (const std::string& c : header) s += (s.empty() ? "" : ", ") + c;
  return s;
}

// One renaming: the file's column `from` becomes `to`, for the mapping's key `key`.
struct Renaming {
  std::string key, from, to;
  bool required = true;  // derivatives are renamed where the table has them
};

}  // namespace

std::string ColumnMapping::validate() const {
  const auto s = signs_of(signs);
  const auto o = offsets_of(offsets_deg);
  for (int j = 0; j < 3; ++j) {
    if (s[j] != 1.0 && s[j] != -1.0)
      return "signs." + std::string(kJoints[j]) + " = " + format_double(s[j]) + ": a sign is +1 or -1";
    if (!std::isfinite(o[j])) return "offsets_deg." + std::string(kJoints[j]) + " must be a finite number";
  }
  if (side != BodySide::kNone && !opensim_coordinates)
    return "side = '" + std::string(spelling(side)) + "' needs opensim_coordinates (--opensim-coordinates)";
  if (opensim_coordinates && opensim_model == OpenSimModel::kFullBody && side == BodySide::kNone)
    return "opensim_model = 'full_body' needs side = 'r' or 'l' (--side r|l)";
  if (opensim_coordinates && opensim_model == OpenSimModel::kMobl && side != BodySide::kNone)
    return "opensim_model = 'mobl' names one arm without a side; side = '" + std::string(spelling(side)) +
           "' is for opensim_model = 'full_body'";
  const std::array<std::pair<const char*, const std::string*>, 4> given{
      {{"time", &columns.time}, {"alpha", &columns.alpha}, {"beta", &columns.beta}, {"gamma", &columns.gamma}}};
  for (std::size_t a = 0; a < given.size(); ++a) {
    if (given[a].second->empty()) continue;
    if (opensim_coordinates && a > 0)
      return std::string("columns.") + given[a].first + " and opensim_coordinates both name the joint angles: give one";
    for (std::size_t b = a + 1; b < given.size(); ++b)
      if (*given[a].second == *given[b].second)
        return std::string("columns.") + given[a].first + " and columns." + given[b].first + " both name column '" +
               *given[a].second + "'";
  }
  return {};
}

bool ColumnMapping::active() const {
  if (opensim_coordinates || !columns.time.empty()) return true;
  for (const std::string& n : joint_names())
    if (!n.empty()) return true;
  for (int j = 0; j < 3; ++j)
    if (signs_of(signs)[j] != 1.0 || offsets_of(offsets_deg)[j] != 0.0) return true;
  return false;
}

std::array<std::string, 3> ColumnMapping::joint_names() const {
  if (opensim_coordinates) return opensim_names(opensim_model, side);
  return {columns.alpha, columns.beta, columns.gamma};
}

void apply_column_mapping(CsvTable& t, const ColumnMapping& m, MappedQuantity quantity, double degree) {
  if (!m.active()) return;
  if (const std::string problem = m.validate(); !problem.empty()) throw InputError(t.source + ": " + problem);
  const bool torques = quantity == MappedQuantity::kTorques;
  const auto names = m.joint_names();
  const auto signs = signs_of(m.signs);
  const auto offsets = offsets_of(m.offsets_deg);
  const std::string prefix = torques ? "tau_" : "";
  // OpenSim's inverse dynamics names a coordinate's generalised force <coordinate>_moment.
  const std::string source_suffix = torques && m.opensim_coordinates ? "_moment" : "";
  // How a renaming is named in messages: `columns.alpha` or `opensim_coordinates (mobl: alpha)`.
  const auto key_of = [&](int j) {
    if (!m.opensim_coordinates) return "columns." + std::string(kJoints[j]);
    std::string model(spelling(m.opensim_model));
    if (m.side != BodySide::kNone) model += ", side " + std::string(spelling(m.side));
    return "opensim_coordinates (" + model + ": " + kJoints[j] + ")";
  };

  std::vector<Renaming> renamings;
  if (!m.columns.time.empty()) renamings.push_back({"columns.time", m.columns.time, "time"});
  for (int j = 0; j < 3; ++j) {
    if (names[j].empty()) continue;
    const std::string key = key_of(j);
    renamings.push_back({key, names[j] + source_suffix, prefix + kJoints[j]});
    if (!torques)
      for (const char* d : kDerivativeSuffixes) renamings.push_back({key, names[j] + d, kJoints[j] + std::string(d), false});
  }
  // Every renaming is checked before the first is made: a column cannot be both names.
  std::string header_where = t.source;
  if (t.header_line) header_where.append(":").append(std::to_string(t.header_line));
  std::vector<std::pair<std::size_t, std::string>> to_rename;
  for (const Renaming& r : renamings) {
    const std::size_t c = t.find_column(r.from);
    if (c == std::string::npos) {
      if (!r.required) continue;
      std::string hint;
      if (m.opensim_coordinates && m.opensim_model == OpenSimModel::kMobl &&
          (t.find_column(r.from + "_r") != std::string::npos || t.find_column(r.from + "_l") != std::string::npos))
        hint = " (it has " + r.from + "_r or " + r.from + "_l: a full-body model's; give --side r|l, side = 'r' or 'l')";
      throw InputError(header_where + ": " + r.key + " names column '" + r.from + "', which the table does not have" +
                       hint + " (its columns: " + column_list(t.header) + ")");
    }
    if (r.from != r.to && t.find_column(r.to) != std::string::npos)
      throw InputError(header_where + ": " + r.key + " reads column '" + r.from + "' as '" + r.to +
                       "', which the table has too");
    to_rename.emplace_back(c, r.to);
  }
  for (const auto& [c, to] : to_rename) t.header[c] = to;

  // Signs and offsets, in the table's unit.
  for (int j = 0; j < 3; ++j) {
    if (torques && offsets[j] != 0.0)
      throw InputError(t.source + ": offsets_deg." + kJoints[j] + " is an angle; a torque file takes signs only");
    if (signs[j] == 1.0 && offsets[j] == 0.0) continue;
    std::vector<std::pair<std::string, double>> targets{{prefix + kJoints[j], offsets[j] * degree}};
    if (!torques)
      for (const char* d : kDerivativeSuffixes) targets.emplace_back(kJoints[j] + std::string(d), 0.0);
    for (const auto& [name, offset] : targets) {
      const std::size_t c = t.find_column(name);
      if (c == std::string::npos) continue;  // a missing column is named by its reader
      for (std::size_t r = 0; r < t.rows.size(); ++r) t.rows[r][c] = format_double(signs[j] * t.number(r, c) + offset);
    }
  }
}

}  // namespace wristlab
