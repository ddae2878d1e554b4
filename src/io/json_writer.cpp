#include "wristlab/io/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace wristlab {

JsonWriter::JsonWriter(std::string& out, int indent)
    : out_(out), indent_(static_cast<std::size_t>(indent < 0 ? 0 : indent)) {}

void JsonWriter::newline(std::size_t depth) {
  out_ += '\n';
  out_.append(depth * indent_, ' ');
}

void JsonWriter::element() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;  // the top-level value
  Level& l = stack_.back();
  if (l.object) throw std::logic_error("JsonWriter: a value inside an object needs a key first");
  // nlohmann's pretty layout: "[\n" before the first element, ",\n" between elements.
  if (l.count++ > 0) out_ += ',';
  newline(stack_.size());
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (stack_.empty() || !stack_.back().object || after_key_)
    throw std::logic_error("JsonWriter: a key outside an object or after another key");
  Level& l = stack_.back();
  if (l.count++ > 0) out_ += ',';
  newline(stack_.size());
  quoted(k);
  out_ += ": ";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object() {
  element();
  out_ += '{';
  stack_.push_back({true, 0});
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  element();
  out_ += '[';
  stack_.push_back({false, 0});
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (stack_.empty() || !stack_.back().object || after_key_)
    throw std::logic_error("JsonWriter: end_object without an open object");
  const bool empty = stack_.back().count == 0;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (stack_.empty() || stack_.back().object)
    throw std::logic_error("JsonWriter: end_array without an open array");
  const bool empty = stack_.back().count == 0;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  element();
  if (!std::isfinite(v)) {
    out_ += "null";
    return *this;
  }
  // nlohmann's own dtoa (Grisu2, shortest digits that round-trip, ".0" on integral values), so
  // that the digits are those of a dump of the same number.
  char buf[64];
  char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, end);
  return *this;
}

JsonWriter& JsonWriter::integer(long long v) {
  element();
  char buf[24];
  out_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  return *this;
}

JsonWriter& JsonWriter::unsigned_integer(unsigned long long v) {
  element();
  char buf[24];
  out_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  element();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::null() {
  element();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  element();
  quoted(s);
  return *this;
}

void JsonWriter::quoted(std::string_view s) {
  // Printable ASCII without quote or backslash is written as it is; anything else (control
  // characters, UTF-8) goes through nlohmann's escaping, which also refuses invalid UTF-8.
  bool plain = true;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
      plain = false;
      break;
    }
  }
  if (plain) {
    out_ += '"';
    out_ += s;
    out_ += '"';
  } else {
    out_ += nlohmann::json(std::string(s)).dump();
  }
}

JsonWriter& JsonWriter::value(const nlohmann::json& j) {
  element();
  // A dump has line breaks only between elements (strings escape theirs): indent each by the
  // current depth.
  const std::string text = j.dump(static_cast<int>(indent_));
  const std::size_t shift = stack_.size() * indent_;
  std::size_t from = 0;
  for (std::size_t nl; (nl = text.find('\n', from)) != std::string::npos; from = nl + 1) {
    out_.append(text, from, nl + 1 - from);
    out_.append(shift, ' ');
  }
  out_.append(text, from, std::string::npos);
  return *this;
}

}  // namespace wristlab
