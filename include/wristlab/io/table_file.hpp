#pragma once
/// \file io/table_file.hpp
/// Tables in the file format their name says: `.sto` and `.mot` are OpenSim Storage files
/// (io/storage.hpp), anything else (and "-", standard input or output) is CSV (io/csv.hpp).
/// Whatever the format, the table read or written is in radians and SI units.

#include <string>

#include "wristlab/io/csv.hpp"
#include "wristlab/io/storage.hpp"

namespace wristlab {

/// A table file's format, from its extension (case as given).
enum class TableFormat {
  kCsv,      ///< anything but .sto and .mot
  kStorage,  ///< .sto: read with the unit its inDegrees says, written in radians (inDegrees=no)
  kMotion,   ///< .mot: read with the unit its inDegrees says, written in degrees (inDegrees=yes)
};
TableFormat table_format(const std::string& path);

/// Reads a CSV or Storage file (read_csv_file(), read_storage()); `options` apply to Storage
/// files. Throws InputError for a file that cannot be opened or is malformed.
CsvTable read_table_file(const std::string& path, const StorageReadOptions& options = {});

/// Writes a table atomically (io/atomic_file.hpp) in the format of `path`, or as CSV on standard
/// output for "-". `name` is the first line of a Storage file ("wristlab simulate").
void write_table_file(const std::string& path, const CsvTable& table, const std::string& name);

}  // namespace wristlab
