#include "wristlab/io/mat_file.hpp"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// matio reports problems through a log function; the default prints to stderr. The message of
// the last failure on this thread goes into the error instead.
thread_local std::string last_matio_message;
void matio_log(int /*level*/, char* message) { last_matio_message = message ? message : ""; }
void quiet_matio() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("wristlab", matio_log); });
}

// matio keeps global state (its log function) and reads v7.3 files through HDF5, whose serial
// build is not thread-safe: the studies read recordings on several threads, so one file at a
// time goes through matio.
std::mutex& matio_lock() {
  static std::mutex m;
  return m;
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

template <class T>
double element(const void* data, std::size_t i) {
  return static_cast<double>(static_cast<const T*>(data)[i]);
}

// Element i of a real numeric variable as a double; false for a class that is not numeric.
bool numeric_element(const matvar_t& v, std::size_t i, double& x) {
  switch (v.class_type) {
    case MAT_C_DOUBLE: x = element<double>(v.data, i); return true;
    case MAT_C_SINGLE: x = element<float>(v.data, i); return true;
    case MAT_C_INT8: x = element<std::int8_t>(v.data, i); return true;
    case MAT_C_UINT8: x = element<std::uint8_t>(v.data, i); return true;
    case MAT_C_INT16: x = element<std::int16_t>(v.data, i); return true;
    case MAT_C_UINT16: x = element<std::uint16_t>(v.data, i); return true;
    case MAT_C_INT32: x = element<std::int32_t>(v.data, i); return true;
    case MAT_C_UINT32: x = element<std::uint32_t>(v.data, i); return true;
    case MAT_C_INT64: x = element<std::int64_t>(v.data, i); return true;
    case MAT_C_UINT64: x = element<std::uint64_t>(v.data, i); return true;
    default: return false;
  }
}

bool is_numeric_class(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16:
    case MAT_C_UINT16: case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

// The table being built: columns of one length.
struct Columns {
  std::string source;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;  // per column
  std::string length_from;                      // the variable that set the length
  std::size_t length = 0;

  void add(const std::string& name, std::vector<std::string> column) {
    for (const std::string& n : names)
      if (n == name) throw InputError(source + ": variable '" + name + "' repeats a column of that name");
    names.push_back(name);
    cells.push_back(std::move(column));
  }
};

// A numeric variable (or field) as one column `name` (a vector) or k columns `name(:,j)`;
// `shown` is its name in messages (`rec.alpha` for a field).
void add_numeric(Columns& out, const matvar_t& v, const std::string& name, const std::string& shown) {
  const std::string what = out.source + ": variable '" + shown + "'";
  if (v.isComplex) throw InputError(what + " is complex; a recording is real");
  if (v.isLogical) throw InputError(what + " is logical (true/false), not a number");
  if (v.rank != 2) throw InputError(what + " has " + std::to_string(v.rank) + " dimensions (a vector or an n x k matrix)");
  const std::size_t r = v.dims[0], c = v.dims[1];
  if (r * c <= 1) return;  // a scalar (a sample rate, a subject's number): not a column
  const bool vector = r == 1 || c == 1;
  const std::size_t n = vector ? r * c : r, k = vector ? 1 : c;
  if (v.data == nullptr) throw InputError(what + " has no data");
  if (out.length_from.empty()) {
    out.length = n;
    out.length_from = shown;
  } else if (n != out.length) {
    throw InputError(what + " has " + std::to_string(n) + " samples, variable '" + out.length_from + "' " +
                     std::to_string(out.length) + " (every vector and every matrix column has one length)");
  }
  for (std::size_t j = 0; j < k; ++j) {
    std::vector<std::string> column(n);
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0;
      numeric_element(v, j * r + i, x);  // column-major
      if (!std::isfinite(x))
        throw InputError(what + ", element " + std::to_string(j * r + i + 1) + ": " + format_number(x) +
                         " is not a finite number");
      column[i] = format_double(x);
    }
    out.add(vector ? name : name + "(:," + std::to_string(j + 1) + ")", std::move(column));
  }
}

void add_variable(Columns& out, const matvar_t& v, const std::string& name, const std::string& shown, bool in_struct) {
  const std::string what = out.source + ": variable '" + shown + "'";
  if (v.class_type == MAT_C_CHAR) return;  // text: a label, not a column
  if (is_numeric_class(v.class_type)) return add_numeric(out, v, name, shown);
  if (v.class_type == MAT_C_STRUCT && !in_struct) {
    if (v.rank != 2 || v.dims[0] * v.dims[1] != 1)
      throw InputError(what + " is a struct array; a recording is one struct (1 x 1) of vectors");
    matvar_t* s = const_cast<matvar_t*>(&v);  // matio's getters take non-const pointers
    const unsigned fields = Mat_VarGetNumberOfFields(s);
    char* const* field_names = Mat_VarGetStructFieldnames(s);
    for (unsigned f = 0; f < fields; ++f) {
      const std::string field_name = field_names && field_names[f] ? field_names[f] : "";
      const matvar_t* field = Mat_VarGetStructFieldByIndex(s, f, 0);
      if (field == nullptr) throw InputError(what + ": field '" + field_name + "' cannot be read");
      // The fields are the columns, under their own names.
      add_variable(out, *field, field_name, shown + "." + field_name, true);
    }
    return;
  }
  const char* kind = v.class_type == MAT_C_CELL     ? "a cell array"
                     : v.class_type == MAT_C_STRUCT ? "a struct inside a struct"
                     : v.class_type == MAT_C_SPARSE ? "sparse"
                     : v.class_type == MAT_C_OBJECT || v.class_type == MAT_C_OPAQUE ? "an object"
                                                                                     : "not numeric";
  throw InputError(what + " is " + kind + " (a recording is numeric vectors, a matrix, or one struct of them)");
}

bool is_matlab_name(const std::string& s) {
  if (s.empty() || s.size() > 63 || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
  return true;
}

}  // namespace

CsvTable read_mat_file(const std::string& path) {
  quiet_matio();
  const std::lock_guard<std::mutex> lock(matio_lock());
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": cannot open file");
  last_matio_message.clear();
  const MatFile mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat)
    throw InputError(path + ": not a MATLAB .mat file (v5, v7 or v7.3) that can be read" +
                     (last_matio_message.empty() ? std::string() : ": " + last_matio_message));
  Columns cols;
  cols.source = path;
  while (true) {
    last_matio_message.clear();
    const MatVar v(Mat_VarReadNext(mat.get()));
    if (!v) break;
    const std::string name = v->name ? v->name : "";
    add_variable(cols, *v, name, name, false);
  }
  if (!last_matio_message.empty()) throw InputError(path + ": cannot read the file: " + last_matio_message);
  if (cols.names.empty())
    throw InputError(path + ": no vector or matrix in the file (a recording is variables time, alpha, ... "
                     "of one length, one struct of them, or a matrix)");
  CsvTable t;
  t.source = path;
  t.header = cols.names;
  // The time column first, where the CSV and Storage readers expect it; the others in order.
  for (std::size_t c = 1; c < t.header.size(); ++c)
    if (t.header[c] == "time") {
      const auto at = static_cast<std::ptrdiff_t>(c);
      std::rotate(t.header.begin(), t.header.begin() + at, t.header.begin() + at + 1);
      std::rotate(cols.cells.begin(), cols.cells.begin() + at, cols.cells.begin() + at + 1);
    }
  t.rows.assign(cols.length, std::vector<std::string>(t.header.size()));
  for (std::size_t c = 0; c < t.header.size(); ++c)
    for (std::size_t r = 0; r < cols.length; ++r) t.rows[r][c] = std::move(cols.cells[c][r]);
  for (std::size_t r = 0; r < cols.length; ++r) t.line_numbers.push_back(r + 1);
  return t;
}

namespace {

// A column to write: numbers (NaN allowed where the table says "nan") or text.
struct OutColumn {
  std::vector<double> numbers;
  std::vector<std::string> text;
  bool is_text = false;
};

// Creates a v5 file of the columns at a temporary name beside `path` and renames it over `path`.
void write_columns(const std::string& path, const std::vector<std::string>& names, std::vector<OutColumn>& columns,
                   std::size_t rows) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const std::string temp = path + ".tmp" + std::to_string(std::random_device{}());
  const std::lock_guard<std::mutex> lock(matio_lock());
  const auto failed = [&](const std::string& what) {
    return InputError(path + ": " + what + (last_matio_message.empty() ? std::string() : ": " + last_matio_message));
  };
  try {
    {
      last_matio_message.clear();
      const MatFile mat(Mat_CreateVer(temp.c_str(), nullptr, MAT_FT_MAT5));
      if (!mat) throw failed("cannot create the file");
      for (std::size_t c = 0; c < names.size(); ++c) {
        std::size_t dims[2] = {rows, 1};
        OutColumn& col = columns[c];
        MatVar v(col.is_text ? Mat_VarCreate(names[c].c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)
                             : Mat_VarCreate(names[c].c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                             col.numbers.data(), MAT_F_DONT_COPY_DATA));
        if (!v) throw failed("cannot write column '" + names[c] + "'");
        // Text: a cell array of char row vectors (MATLAB's cellstr), each copied by matio.
        for (std::size_t r = 0; col.is_text && r < rows; ++r) {
          std::size_t text_dims[2] = {1, col.text[r].size()};
          matvar_t* cell = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, text_dims, col.text[r].data(), 0);
          if (!cell) throw failed("cannot write column '" + names[c] + "'");
          Mat_VarSetCell(v.get(), static_cast<int>(r), cell);  // the cell array owns it from here
        }
        if (Mat_VarWrite(mat.get(), v.get(), MAT_COMPRESSION_ZLIB) != 0)
          throw failed("cannot write column '" + names[c] + "'");
      }
    }
    std::filesystem::rename(temp, target);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

void check_names(const std::string& path, const CsvTable& t) {
  for (const std::string& name : t.header)
    if (!is_matlab_name(name)) throw InputError(path + ": column '" + name + "' is not a MATLAB variable name");
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (t.rows[r].size() != t.header.size())
      throw InputError(path + ": data row " + std::to_string(r + 1) + " has " + std::to_string(t.rows[r].size()) +
                       " cells, the header " + std::to_string(t.header.size()));
}

}  // namespace

void write_mat_file(const std::string& path, const CsvTable& t) {
  quiet_matio();
  // Everything is checked and converted before the file is created.
  check_names(path, t);
  std::vector<OutColumn> columns(t.header.size());
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    columns[c].numbers.resize(t.rows.size());
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (!parse_number(t.rows[r][c], columns[c].numbers[r]))
        throw InputError(path + ": data row " + std::to_string(r + 1) + ", column '" + t.header[c] +
                         "' is not a finite number (a .mat file holds numbers here)");
  }
  write_columns(path, t.header, columns, t.rows.size());
}

void write_mat_summary_table(const std::string& path, const CsvTable& t) {
  quiet_matio();
  check_names(path, t);
  std::vector<OutColumn> columns(t.header.size());
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    OutColumn& col = columns[c];
    col.numbers.resize(t.rows.size());
    for (std::size_t r = 0; r < t.rows.size() && !col.is_text; ++r) {
      const std::string& cell = t.rows[r][c];
      if (cell == "nan") col.numbers[r] = std::numeric_limits<double>::quiet_NaN();
      else col.is_text = !parse_number(cell, col.numbers[r]);
    }
    if (col.is_text)
      for (const auto& row : t.rows) col.text.push_back(row[c]);
  }
  write_columns(path, t.header, columns, t.rows.size());
}

}  // namespace wristlab
