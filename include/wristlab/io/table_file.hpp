#pragma once
/// \file io/table_file.hpp
/// Tables in the file format their name says: `.sto` and `.mot` are OpenSim Storage files
/// (io/storage.hpp), `.mat` MATLAB files (io/mat_file.hpp), anything else (and "-", standard
/// input or output) is CSV (io/csv.hpp). Whatever the format, the table read or written is in
/// radians and SI units, its columns under the project's names (io/column_mapping.hpp).

#include <string>

#include "wristlab/io/csv.hpp"
#include "wristlab/io/storage.hpp"

namespace wristlab {

/// A table file's format, from its extension (case as given).
enum class TableFormat {
  kCsv,      ///< anything but .sto and .mot
  kStorage,  ///< .sto: read with the unit its inDegrees says, written in radians (inDegrees=no)
  kMotion,   ///< .mot: read with the unit its inDegrees says, written in degrees (inDegrees=yes)
  kMat,      ///< .mat: MATLAB v5, v7 or v7.3 read, v5 written; angles as CSV's
};
TableFormat table_format(const std::string& path);

/// How to read a table file.
struct TableReadOptions {
  ColumnMapping mapping;                              ///< applied to every format
  MappedQuantity quantity = MappedQuantity::kAngles;  ///< what the mapped columns hold
  /// The unit of CSV's and .mat's angle columns (a Storage file's is its inDegrees): the unit
  /// offsets_deg are converted to; the columns themselves are converted by their reader.
  bool csv_angles_in_degrees = false;
};

/// Reads a CSV, Storage or .mat file (read_csv_file(), read_storage(), read_mat_file()) and
/// maps its columns. Throws InputError for a file that cannot be opened or is malformed.
CsvTable read_table_file(const std::string& path, const TableReadOptions& options = {});

/// Writes a table atomically (io/atomic_file.hpp) in the format of `path`, or as CSV on standard
/// output for "-". `name` is the first line of a Storage file ("wristlab simulate").
void write_table_file(const std::string& path, const CsvTable& table, const std::string& name);

}  // namespace wristlab
