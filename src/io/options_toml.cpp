#include "wristlab/io/options_toml.hpp"

#include <filesystem>

#include "wristlab/io/options_doc.hpp"

namespace wristlab {

std::string enum_refusal(std::string_view given, const std::vector<std::string_view>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) list.append(i + 1 == names.size() ? " or " : ", ");
    list.append(names[i]);
  }
  if (given.empty()) return "one of " + list;
  // One convention for every enum word: snake_case. Name the right spelling of another one.
  std::string snake(given);
  for (char& c : snake)
    if (c == '-' || c == ' ') c = '_';
  std::string out = "'";
  out.append(given);
  for (std::string_view n : names)
    if (n == snake) return out + "' is spelled '" + snake + "'";
  return out + "' is not one of " + list;
}

std::string OptionReader::number_text(double x) { return option_number_text(x); }

void OptionWriter::path(std::string_view key, std::string& value, std::string_view) {
  out_.insert_or_assign(key, value.empty() ? value
                                           : std::filesystem::absolute(value).lexically_normal().string());
}

}  // namespace wristlab
