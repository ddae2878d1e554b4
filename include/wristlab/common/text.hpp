#pragma once
/// \file common/text.hpp
/// Small text helpers shared by the readers and the messages of every module.

#include <sstream>
#include <string>
#include <string_view>

namespace wristlab {

/// `s` without its leading and trailing spaces, tabs and carriage returns.
inline std::string trim_blanks(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

/// A value as a message shows it (the stream's default: 6 significant digits).
inline std::string message_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace wristlab
