// libFuzzer target: TOML as the study configs are read (io/toml with located errors, and the
// strict option tables of io/toml_options on every table, each key read as every type).
#include "fuzz_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"

namespace {

void read_options(const toml::table& table, const std::string& path) {
  using namespace wristlab;
  TomlOptions o(&table, "fuzz.toml", path);
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    (void)o.where(k);
    (void)toml_location("fuzz.toml", node);
    try {
      (void)o.number(k, 0.0, -1e300, 1e300);
    } catch (const InputError&) {
    }
    try {
      (void)o.integer(k, 0, -1000000, 1000000);
    } catch (const InputError&) {
    }
    try {
      (void)o.boolean(k, false);
    } catch (const InputError&) {
    }
    try {
      (void)o.string(k, "", {"a", "b"});
    } catch (const InputError&) {
    }
    if (const toml::table* sub = node.as_table()) read_options(*sub, path.empty() ? k : path + "." + k);
  }
  o.finish();  // every key was read (a getter that refuses a value still counts it read)
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wristlab;
  toml::table root;
  try {
    root = parse_toml(fuzz::text(data, size), "fuzz.toml");
  } catch (const InputError&) {
    return 0;  // a syntax error, refused with its location
  }
  read_options(root, "");  // an InputError escaping here (from finish()) is a finding
  return 0;
}
