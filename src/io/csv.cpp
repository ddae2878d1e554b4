#include "wristlab/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/text.hpp"

namespace wristlab {
namespace {

std::vector<std::string> split(const std::string& line, char delimiter) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delimiter, start);
    cells.push_back(trim_blanks(std::string_view(line).substr(start, end - start)));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return cells;
}

}  // namespace

std::size_t CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::string::npos;
}

std::size_t CsvTable::column(std::string_view name) const {
  const std::size_t i = find_column(name);
  if (i == std::string::npos) {
    std::string h;
    for (const std::string& c : header) h += (h.empty() ? "" : ",") + c;
    throw InputError(source + ": missing column '" + std::string(name) + "' (header: " + h + ")");
  }
  return i;
}

std::string CsvTable::where(std::size_t row, std::size_t col) const {
  std::ostringstream os;
  os << source << ":" << line_numbers.at(row) << " (data row " << row + 1 << "), column '"
     << header.at(col) << "'";
  return os.str();
}

namespace {

// The cell as a number: a parse failure or a non-finite value (from_chars reads "nan", "inf").
enum class Parsed { kNumber, kNotNumber, kNotFinite };
Parsed parse_cell(std::string_view cell, double& v) {
  const char* first = cell.data();
  const char* last = first + cell.size();
  if (!cell.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (cell.empty() || ec != std::errc() || ptr != last) return Parsed::kNotNumber;
  return std::isfinite(v) ? Parsed::kNumber : Parsed::kNotFinite;
}

}  // namespace

bool parse_number(std::string_view cell, double& value) {
  double v = 0.0;
  if (parse_cell(cell, v) != Parsed::kNumber) return false;
  value = v;
  return true;
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& cell = rows.at(row).at(col);
  double v = 0.0;
  switch (parse_cell(cell, v)) {
    case Parsed::kNotNumber: throw InputError(where(row, col) + ": '" + cell + "' is not a number");
    case Parsed::kNotFinite: throw InputError(where(row, col) + ": '" + cell + "' is not finite");
    case Parsed::kNumber: break;
  }
  return v;
}

CsvTable read_csv(std::istream& in, const std::string& source) {
  CsvTable t = read_delimited(in, source, ',', 0);
  if (t.header.empty()) throw InputError(source + ": empty file (no header row)");
  return t;
}

CsvTable read_delimited(std::istream& in, const std::string& source, char delimiter,
                        std::size_t lines_before) {
  CsvTable t;
  t.source = source;
  std::string line;
  std::size_t line_no = lines_before;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim_blanks(line);
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> cells = split(s, delimiter);
    if (!have_header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty())
          throw InputError(source + ":" + std::to_string(line_no) + ": header column " +
                           std::to_string(i + 1) + " has no name");
        for (std::size_t j = 0; j < i; ++j)
          if (cells[j] == cells[i])
            throw InputError(source + ":" + std::to_string(line_no) + ": column '" + cells[i] +
                             "' appears twice in the header");
      }
      t.header = std::move(cells);
      t.header_line = line_no;
      have_header = true;
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(source + ":" + std::to_string(line_no) + " (data row " +
                       std::to_string(t.rows.size() + 1) + "): " + std::to_string(cells.size()) +
                       " columns, the header has " + std::to_string(t.header.size()));
    t.rows.push_back(std::move(cells));
    t.line_numbers.push_back(line_no);
  }
  if (in.bad()) throw InputError(source + ": read error");
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  if (path == "-") return read_csv(std::cin, "<stdin>");
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open file");
  return read_csv(f, path);
}

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

std::string format_number(double v) { return std::isfinite(v) ? format_double(v) : "nan"; }

void append_double(std::string& out, double v) {
  // std::to_chars with a precision is printf's %.17g (the standard defines it so), without the
  // locale and format-string work of snprintf.
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17).ptr);
}

void append_number(std::string& out, double v) {
  if (std::isfinite(v)) append_double(out, v);
  else out += "nan";
}

void write_csv(std::ostream& out, const CsvTable& table) {
  const auto line = [&out](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) out << (c ? "," : "") << csv_field(cells[c]);
    out << '\n';
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace wristlab
