#include "wristlab/io/options_doc.hpp"

#include <charconv>
#include <limits>

namespace wristlab {

std::string option_number_text(double x) {
  if (x == std::numeric_limits<double>::max()) return "inf";
  if (x == -std::numeric_limits<double>::max()) return "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string range_text(Range range) {
  std::string out = "[";
  out.append(option_number_text(range.min));
  out.append(", ");
  out.append(option_number_text(range.max));
  out.append("]");
  return out;
}

namespace {

std::string joined(const std::vector<std::string>& items, bool quote) {
  std::string out;
  for (const std::string& i : items) {
    if (!out.empty()) out.append(", ");
    if (quote) out.append("\"");
    out.append(i);
    if (quote) out.append("\"");
  }
  return out;
}

}  // namespace

void OptionDocWriter::add(std::string_view key, const std::vector<std::string>& values, Kind kind,
                          const std::vector<std::string>& words, Range range, std::string_view unit,
                          std::string_view doc) {
  OptionRow row;
  row.key = prefix_;
  row.key.append(key);
  row.unit = unit;
  row.doc = doc;
  switch (kind) {
    case Kind::kBool:
      row.value = values.front();
      row.allowed = "true, false";
      break;
    case Kind::kNumber:
      row.value = values.front();
      row.allowed = range_text(range);
      break;
    case Kind::kNumberList:
      row.value = "[" + joined(values, false) + "]";
      row.allowed = "list, each in " + range_text(range);
      break;
    case Kind::kWord:
      row.value = joined(values, true);
      row.allowed = joined(words, false);
      break;
    case Kind::kWordList:
      row.value = "[" + joined(values, true) + "]";
      row.allowed = "list of " + joined(words, false);
      break;
    case Kind::kText:
      row.value = joined(values, true);
      row.allowed = "text";
      break;
    case Kind::kTextList:
      row.value = "[" + joined(values, true) + "]";
      row.allowed = "list of text";
      break;
    case Kind::kPath:
      row.value = joined(values, true);
      row.allowed = "file";
      break;
  }
  rows_.push_back(std::move(row));
}

std::string OptionDocWriter::sub_prefix(std::string_view key) const {
  std::string out = prefix_;
  if (!key.empty()) {
    out.append(key);
    out.append(".");
  }
  return out;
}

namespace {

// A table cell: '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::string options_markdown(const std::vector<OptionRow>& rows) {
  std::ostringstream os;
  os << "| key | default | allowed | unit | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const OptionRow& r : rows)
    os << "| `" << r.key << "` | `" << r.value << "` | " << cell(r.allowed) << " | " << cell(r.unit) << " | "
       << cell(r.doc) << " |\n";
  return os.str();
}

}  // namespace wristlab
