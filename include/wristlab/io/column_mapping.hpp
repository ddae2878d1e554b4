#pragma once
/// \file io/column_mapping.hpp
/// Which columns of a table are the model's joint angles (or torques), under the names,
/// signs and zeros of the file rather than of the project: a declared mapping
///
///     columns = { alpha = "pro_sup_r", beta = "wrist_flex_r", gamma = "wrist_dev_r" }
///     signs = { beta = -1 }           each +1 or -1 (default +1)
///     offsets_deg = { alpha = 90 }    added after the sign [deg] (default 0)
///
/// or the built-in names of OpenSim's models (`opensim_coordinates`, `opensim_model`, `side`).
/// A file's value v of a mapped angle is read as sign * v + offset; its derivatives
/// (`<name>_dot`, `<name>_ddot`) as sign * v. The names are read exactly: a side suffix
/// (`pro_sup_r`) is part of a name, never a derivative's suffix. docs/formats.md lists the
/// models' names against the thesis's conventions.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/io/csv.hpp"

namespace wristlab {

/// The OpenSim models whose coordinate names are built in.
enum class OpenSimModel {
  kMobl,      ///< the wrist model, Holzbaur 2005 and MoBL-ARMS: pro_sup, flexion, deviation
  kFullBody,  ///< Hamner 2010, Rajagopal 2015: pro_sup_<side>, wrist_flex_<side>, wrist_dev_<side>
};
constexpr std::array<Spelling<OpenSimModel>, 2> option_spellings(OpenSimModel) {
  return {{{OpenSimModel::kMobl, "mobl", "pro_sup, flexion, deviation (wrist model, Holzbaur 2005, MoBL-ARMS)"},
           {OpenSimModel::kFullBody, "full_body",
            "pro_sup_<side>, wrist_flex_<side>, wrist_dev_<side> (Hamner 2010, Rajagopal 2015)"}}};
}

/// The arm of a full-body model.
enum class BodySide { kNone, kRight, kLeft };
constexpr std::array<Spelling<BodySide>, 3> option_spellings(BodySide) {
  return {{{BodySide::kNone, "none", "no side (models of one arm)"},
           {BodySide::kRight, "r", "the right arm (suffix _r)"},
           {BodySide::kLeft, "l", "the left arm (suffix _l)"}}};
}

/// The file's names of time and the three joint angles ("": the project's own name).
struct MappedColumns {
  std::string time, alpha, beta, gamma;
  template <class Fields>
  void fields(Fields& f) {
    f("time", time, "the file's column of time [s] (\"\": time)");
    f("alpha", alpha, "the file's column of alpha, pronation-supination (\"\": alpha)");
    f("beta", beta, "the file's column of beta, flexion-extension (\"\": beta)");
    f("gamma", gamma, "the file's column of gamma, radial-ulnar deviation (\"\": gamma)");
  }
};

/// Per-joint signs: +1 or -1.
struct MappedSigns {
  double alpha = 1.0, beta = 1.0, gamma = 1.0;
  template <class Fields>
  void fields(Fields& f) {
    f("alpha", alpha, Range{-1, 1}, "", "+1 or -1: the file's alpha times this");
    f("beta", beta, Range{-1, 1}, "", "+1 or -1: the file's beta times this");
    f("gamma", gamma, Range{-1, 1}, "", "+1 or -1: the file's gamma times this");
  }
};

/// Per-joint offsets added after the sign [deg].
struct MappedOffsets {
  double alpha = 0.0, beta = 0.0, gamma = 0.0;
  template <class Fields>
  void fields(Fields& f) {
    f("alpha", alpha, Range{-360, 360}, "deg", "added to alpha after its sign");
    f("beta", beta, Range{-360, 360}, "deg", "added to beta after its sign");
    f("gamma", gamma, Range{-360, 360}, "deg", "added to gamma after its sign");
  }
};

/// What a mapped table holds: the joint angles (and their derivatives), or joint torques.
enum class MappedQuantity {
  kAngles,   ///< alpha, beta, gamma, alpha_dot, ..., alpha_ddot, ...
  kTorques,  ///< tau_alpha, tau_beta, tau_gamma (OpenSim's inverse dynamics: <name>_moment)
};

/// The mapping of a file's columns onto the project's (see the file comment).
struct ColumnMapping {
  MappedColumns columns;
  MappedSigns signs;
  MappedOffsets offsets_deg;
  /// Read the built-in names of `opensim_model` (and `side`) as alpha, beta, gamma.
  bool opensim_coordinates = false;
  OpenSimModel opensim_model = OpenSimModel::kMobl;
  BodySide side = BodySide::kNone;

  template <class Fields>
  void fields(Fields& f) {
    f("columns", columns, "the file's names of time, alpha, beta, gamma");
    f("signs", signs, "per joint, +1 or -1: the file's angle times this");
    f("offsets_deg", offsets_deg, "per joint, added after the sign");
    f("opensim_coordinates", opensim_coordinates,
      "read the OpenSim coordinates of opensim_model (and side) as alpha, beta, gamma");
    f("opensim_model", opensim_model, "which OpenSim model's names opensim_coordinates reads");
    f("side", side, "full-body OpenSim models: which arm");
  }
  /// The cross-field rules: signs +-1, finite offsets, a side only with the full-body names
  /// (and those only with a side), no name given twice, explicit names or OpenSim's, not both.
  std::string validate() const;

  /// Whether anything is mapped, signed or offset (false: the table is read as it is).
  bool active() const;
  /// The file's names of alpha, beta, gamma ("" where the project's own name is read).
  std::array<std::string, 3> joint_names() const;
};

/// Renames the mapped columns of a table to the project's names (for kTorques, `tau_alpha`
/// ...) and applies signs and offsets; `degree` is one degree in the unit the table's angles
/// are in (1 for degrees, pi/180 for radians). Does nothing for an inactive mapping. Throws
/// InputError naming the file, the key (`columns.alpha`) and the column: a mapped column the
/// table does not have, a name the table has already (`alpha` beside a column read as alpha),
/// an offset for torques, a mapped cell that is not a finite number.
void apply_column_mapping(CsvTable& table, const ColumnMapping& mapping, MappedQuantity quantity,
                          double degree);

}  // namespace wristlab
