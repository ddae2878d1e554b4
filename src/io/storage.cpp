#include "wristlab/io/storage.hpp"

#include <algorithm>
#include <charconv>
#include <istream>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "wristlab/common/error.hpp"
#include "wristlab/common/text.hpp"
#include "wristlab/common/units.hpp"

namespace wristlab {
namespace {

std::string at_line(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line);
}

// A header line key=value and where it was.
struct HeaderKey {
  std::string key, value;
  std::size_t line = 0;
};

struct Header {
  std::vector<HeaderKey> keys;
  std::size_t end_line = 0;  // the line of `endheader`
  const HeaderKey* find(std::string_view key) const {
    for (const HeaderKey& k : keys)
      if (k.key == key) return &k;
    return nullptr;
  }
};

std::size_t count_value(const std::string& source, const HeaderKey& k) {
  std::size_t n = 0;
  const char* last = k.value.data() + k.value.size();
  const auto [ptr, ec] = std::from_chars(k.value.data(), last, n);
  if (k.value.empty() || ec != std::errc() || ptr != last)
    throw InputError(at_line(source, k.line) + ": " + k.key + "=" + k.value + " is not a count");
  return n;
}

// The header lines up to `endheader`, with the keys OpenSim defines checked.
Header read_header(std::istream& in, const std::string& source) {
  Header h;
  std::string raw;
  std::size_t line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim_blanks(raw);
    if (line == "endheader") {
      h.end_line = line_no;
      break;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;  // the table's name or free text
    HeaderKey k{trim_blanks(std::string_view(line).substr(0, eq)), trim_blanks(std::string_view(line).substr(eq + 1)), line_no};
    if (k.key.empty()) throw InputError(at_line(source, line_no) + ": header line '" + line + "' has no key");
    if (const HeaderKey* first = h.find(k.key))
      throw InputError(at_line(source, line_no) + ": header key '" + k.key + "' repeats line " +
                       std::to_string(first->line));
    if (k.key == "version" && k.value != "1")
      throw InputError(at_line(source, line_no) + ": version=" + k.value + " (only version=1 is read)");
    if (k.key == "nRows" || k.key == "nColumns") count_value(source, k);
    if (k.key == "inDegrees" && k.value != "yes" && k.value != "no")
      throw InputError(at_line(source, line_no) + ": inDegrees=" + k.value + " (yes or no)");
    if (k.key == "wrist_coordinates" && k.value != "opensim")
      throw InputError(at_line(source, line_no) + ": wrist_coordinates=" + k.value + " (only 'opensim' is known)");
    h.keys.push_back(std::move(k));
  }
  if (in.bad()) throw InputError(source + ": read error");
  if (line_no == 0) throw InputError(source + ": empty file (no Storage header)");
  if (h.end_line == 0)
    throw InputError(source + ": no 'endheader' line: the header runs from line 1 to the end of "
                     "the file (line " + std::to_string(line_no) + ")");
  return h;
}

bool has_unit_suffix(std::string_view name) {
  const auto ends = [&](std::string_view s) {
    return name.size() > s.size() && name.substr(name.size() - s.size()) == s;
  };
  return ends("_deg") || ends("_rad");
}

}  // namespace

bool is_angle_column(std::string_view name) {
  for (std::string_view j : {"alpha", "beta", "gamma"})
    if (name == j || (name.size() > j.size() && name.substr(0, j.size()) == j && name[j.size()] == '_'))
      return true;
  return false;
}

CsvTable read_storage(std::istream& in, const std::string& source, const StorageReadOptions& o) {
  const Header h = read_header(in, source);
  CsvTable t = read_delimited(in, source, '\t', h.end_line);
  if (t.header.empty())
    throw InputError(at_line(source, h.end_line) + ": no column header row after 'endheader'");
  const auto header_where = [&] { return at_line(source, t.header_line); };
  for (const std::string& name : t.header)
    if (name.find(' ') != std::string::npos)
      throw InputError(header_where() + ": column name '" + name + "' holds a space: columns are separated by tabs");
  if (t.header.front() != "time")
    throw InputError(header_where() + ": the first column is '" + t.header.front() + "', not 'time'");

  // The mapped columns under the project's names, in the file's unit (before inDegrees, so the
  // mapped columns are angles).
  const HeaderKey* degrees = h.find("inDegrees");
  ColumnMapping mapping = o.mapping;
  if (!mapping.active() && h.find("wrist_coordinates") != nullptr) mapping.opensim_coordinates = true;
  apply_column_mapping(t, mapping, o.quantity, degrees && degrees->value == "yes" ? 1.0 : kDeg);

  if (const HeaderKey* k = h.find("nColumns"); k && count_value(source, *k) != t.header.size())
    throw InputError(at_line(source, k->line) + ": nColumns=" + k->value + " but the column header row has " +
                     std::to_string(t.header.size()) + " columns");
  if (const HeaderKey* k = h.find("nRows"); k && count_value(source, *k) != t.rows.size())
    throw InputError(at_line(source, k->line) + ": nRows=" + k->value + " but the file has " +
                     std::to_string(t.rows.size()) + " data rows" +
                     (t.rows.empty() ? std::string()
                                     : " (lines " + std::to_string(t.line_numbers.front()) + "-" +
                                           std::to_string(t.line_numbers.back()) + ")"));

  // Angles: the unit is the header's, in radians from here on.
  std::vector<std::size_t> angles;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (!is_angle_column(t.header[c])) continue;
    if (has_unit_suffix(t.header[c]))
      throw InputError(header_where() + ": column '" + t.header[c] +
                       "': a Storage file gives the unit of its angles with inDegrees, not in column names");
    angles.push_back(c);
  }
  if (!angles.empty() && degrees == nullptr)
    throw InputError(at_line(source, h.end_line) + ": the header (lines 1-" + std::to_string(h.end_line) +
                     ") has no inDegrees key and the table has angle column '" + t.header[angles.front()] +
                     "': say inDegrees=yes or inDegrees=no");
  const double scale = degrees && degrees->value == "yes" ? kDeg : 1.0;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c : angles) {
      const double v = t.number(r, c);  // refuses a cell that is not a finite number
      if (scale != 1.0) t.rows[r][c] = format_double(v * scale);
    }
  return t;
}

void write_storage(std::ostream& out, const CsvTable& t, const std::string& destination,
                   const StorageWriteOptions& o) {
  if (t.header.empty() || t.header.front() != "time")
    throw InputError(destination + ": a Storage file starts with a 'time' column; this table starts with '" +
                     (t.header.empty() ? std::string() : t.header.front()) + "'");
  // Everything is checked and converted before the first byte is written.
  std::vector<std::vector<std::string>> rows = t.rows;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != t.header.size())
      throw InputError(destination + ": data row " + std::to_string(r + 1) + " has " +
                       std::to_string(rows[r].size()) + " cells, the header " + std::to_string(t.header.size()));
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      double v = 0.0;
      if (!parse_number(rows[r][c], v))
        throw InputError(destination + ": data row " + std::to_string(r + 1) + ", column '" + t.header[c] +
                         "': '" + rows[r][c] + "' is not a finite number (a Storage file holds numbers only)");
      if (o.in_degrees && is_angle_column(t.header[c])) rows[r][c] = format_double(v / kDeg);
    }
  }
  out << o.name << "\nversion=1\nnRows=" << rows.size() << "\nnColumns=" << t.header.size()
      << "\ninDegrees=" << (o.in_degrees ? "yes" : "no") << "\nwristlab_version=" << WRISTLAB_VERSION
      << "\nUnits are S.I. units (second, meters, Newtons, ...)\n"
      << (o.in_degrees ? "Angles are in degrees.\n" : "Angles are in radians.\n") << "endheader\n";
  const auto line = [&out](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) out << (c ? "\t" : "") << cells[c];
    out << '\n';
  };
  line(t.header);
  for (const auto& row : rows) line(row);
}

}  // namespace wristlab
