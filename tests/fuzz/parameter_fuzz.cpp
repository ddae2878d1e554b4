// libFuzzer target: parameter files (io/parameter_file): a preset plus overrides, at the root
// or under [parameters]; what it accepts must pass the model's own validation.
#include "fuzz_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wristlab;
  try {
    const toml::table root = parse_toml(fuzz::text(data, size), "fuzz.toml");
    const toml::table* sub = root["parameters"].as_table();
    const Parameters p = sub ? parameters_from_toml(*sub, "fuzz.toml", "parameters")
                             : parameters_from_toml(root, "fuzz.toml", "");
    fuzz::require(validate(p).empty());
  } catch (const InputError&) {
  }
  return 0;
}
