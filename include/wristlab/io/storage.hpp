#pragma once
/// \file io/storage.hpp
/// OpenSim Storage files (.sto, .mot), the tables OpenSim, Moco and SCONE read and write:
///
///     name of the table             (optional: a first line without '=')
///     version=1                     key=value lines; lines without '=' are free text
///     nRows=2                       the number of data rows (checked when given)
///     nColumns=4                    the number of columns, time included (checked when given)
///     inDegrees=yes                 the unit of the angle columns: yes (degrees) or no (radians)
///     endheader
///     time<TAB>alpha<TAB>beta<TAB>gamma
///     0<TAB>10<TAB>-5<TAB>2.5
///     0.01<TAB>10.2<TAB>-5.1<TAB>2.5
///
/// Cells are separated by tabs (spaces around them are ignored); the first column is `time`.
/// Angle columns (is_angle_column()) are converted to radians as they are read, so the table
/// read is in the units of the rest of the project (radians, SI); docs/formats.md.

#include <iosfwd>
#include <string>
#include <string_view>

#include "wristlab/io/column_mapping.hpp"
#include "wristlab/io/csv.hpp"

namespace wristlab {

/// How to read a Storage file.
struct StorageReadOptions {
  /// Which columns are the joint angles (or torques), with signs and offsets
  /// (io/column_mapping.hpp): OpenSim's names of a model's wrist coordinates (MoBL-ARMS, Saul et
  /// al. 2015; Holzbaur et al. 2005: `pro_sup`, `flexion`, `deviation`; full-body models:
  /// `pro_sup_r`, ...), or any names. Applied before inDegrees, so the mapped columns are
  /// angles. A file asks for MoBL-ARMS's names with the header line `wrist_coordinates=opensim`.
  /// Default: nothing mapped.
  ColumnMapping mapping;
  MappedQuantity quantity = MappedQuantity::kAngles;  ///< what the mapping's columns hold
};

/// Reads a Storage table; angle columns come out in radians (format_double() text, so a value
/// written in radians is read back bit for bit). Refused with an InputError naming the file and
/// line: an empty file, a header without `endheader`, a bad header line (no key, a repeated
/// key, a version other than 1, nRows or nColumns that is not a count, inDegrees other than
/// yes or no), no column header row, a first column other than `time`, column names not
/// separated by tabs, a unit suffix (`_deg`, `_rad`) on an angle column, nColumns or nRows that
/// disagree with the table, a row of another width, a missing inDegrees in a file with angle
/// columns, a mapping naming a column the file lacks or one it has already (ColumnMapping), and angle cells that are not finite
/// numbers. Other cells are checked where they are used (CsvTable::number()).
CsvTable read_storage(std::istream& in, const std::string& source,
                      const StorageReadOptions& options = {});

/// How to write a Storage file.
struct StorageWriteOptions {
  std::string name = "wristlab";  ///< the first line: what the table is
  bool in_degrees = false;        ///< angle columns in degrees (inDegrees=yes), as .mot files are
};

/// Writes a table (angles in radians, as everywhere in the project) as a Storage file with
/// version, nRows, nColumns, inDegrees and the version of wristlab in its header. Throws an
/// InputError, naming `destination`, the row and the column, when the first column is not
/// `time` or a cell is not a finite number (a Storage file holds numbers only).
void write_storage(std::ostream& out, const CsvTable& table, const std::string& destination,
                   const StorageWriteOptions& options = {});

/// Whether a column holds a joint angle or one of its derivatives, in radians (per second,
/// per second squared): `alpha`, `beta`, `gamma`, or a name that starts with `alpha_`,
/// `beta_`, `gamma_` (`alpha_dot`, `beta_ddot`, `gamma_planned`). These are the columns
/// inDegrees applies to.
bool is_angle_column(std::string_view name);

}  // namespace wristlab
