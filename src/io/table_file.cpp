#include "wristlab/io/table_file.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/mat_file.hpp"

namespace wristlab {

TableFormat table_format(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".sto") return TableFormat::kStorage;
  if (ext == ".mot") return TableFormat::kMotion;
  if (ext == ".mat") return TableFormat::kMat;
  return TableFormat::kCsv;
}

CsvTable read_table_file(const std::string& path, const TableReadOptions& options) {
  const TableFormat format = path == "-" ? TableFormat::kCsv : table_format(path);
  if (format == TableFormat::kStorage || format == TableFormat::kMotion) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path + ": cannot open file");
    StorageReadOptions so;
    so.mapping = options.mapping;
    so.quantity = options.quantity;
    return read_storage(f, path, so);
  }
  CsvTable t = format == TableFormat::kMat ? read_mat_file(path) : read_csv_file(path);
  apply_column_mapping(t, options.mapping, options.quantity, options.csv_angles_in_degrees ? 1.0 : kDeg);
  return t;
}

void write_table_file(const std::string& path, const CsvTable& table, const std::string& name) {
  // Formatted (and checked) in memory first: a refused table leaves no file behind.
  std::ostringstream text;
  const TableFormat format = path == "-" ? TableFormat::kCsv : table_format(path);
  if (format == TableFormat::kMat) return write_mat_file(path, table);
  if (format == TableFormat::kCsv) {
    write_csv(text, table);
  } else {
    StorageWriteOptions o;
    o.name = name;
    o.in_degrees = format == TableFormat::kMotion;
    write_storage(text, table, path, o);
  }
  if (path == "-") std::cout << text.str() << std::flush;
  else write_file_atomically(path, [&](std::ostream& f) { f << text.str(); });
}

}  // namespace wristlab
