#pragma once
/// \file io/csv.hpp
/// Strict CSV tables: a header row, then rows of the same width. Numbers are parsed strictly
/// (no trailing text, no NaN or infinity); every error names the source, the line, the data row
/// and the column.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace wristlab {

/// A CSV file as read: header names and the raw cells of each data row.
struct CsvTable {
  std::string source;                           ///< file name (or "<stdin>") for errors
  std::vector<std::string> header;              ///< column names, trimmed
  std::vector<std::vector<std::string>> rows;   ///< cells, trimmed
  std::vector<std::size_t> line_numbers;        ///< 1-based file line of each row
  std::size_t header_line = 0;                  ///< 1-based file line of the header row

  /// Index of a column; throws InputError naming the missing column and the header.
  std::size_t column(std::string_view name) const;
  /// Index of a column, or npos.
  std::size_t find_column(std::string_view name) const;
  /// The number in a cell; throws InputError naming line, row and column when it is not a
  /// finite number.
  double number(std::size_t row, std::size_t col) const;
  /// "source:line L (data row R), column 'name'" for error messages.
  std::string where(std::size_t row, std::size_t col) const;
};

/// Reads a table. Blank lines and lines starting with '#' are skipped. Throws InputError on an
/// empty input, an empty or duplicated column name, or a row whose width differs from the
/// header's.
CsvTable read_csv(std::istream& in, const std::string& source);
/// read_csv() on a file; "-" reads standard input.
CsvTable read_csv_file(const std::string& path);
/// As read_csv() with `delimiter` between cells, for a stream of which `lines_before` lines are
/// already read (errors count lines from the start of the file). An input without a header row
/// gives a table without columns instead of an error, for the caller to name what is missing.
CsvTable read_delimited(std::istream& in, const std::string& source, char delimiter,
                        std::size_t lines_before);
/// Writes a table as CSV: the header row, then each row, fields quoted where needed.
void write_csv(std::ostream& out, const CsvTable& table);

/// A whole cell as a finite number (strict: no trailing text, no NaN or infinity; a leading '+'
/// is allowed), or false.
bool parse_number(std::string_view cell, double& value);

/// A double with 17 significant digits (round-trips exactly).
std::string format_double(double v);
/// format_double(), or "nan" for a value that is not finite.
std::string format_number(double v);
/// Append format_double(v) or format_number(v) to `out` (no temporary string).
void append_double(std::string& out, double v);
void append_number(std::string& out, double v);
/// A CSV field: as it is, or quoted (with doubled quotes) when it holds a comma, quote or newline.
std::string csv_field(const std::string& s);

}  // namespace wristlab
