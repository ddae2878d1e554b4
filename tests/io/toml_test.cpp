#include "wristlab/io/toml.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Toml, ASyntaxErrorNamesSourceLineAndColumn) {
  const std::string e = error_of([] { parse_toml("a = 1\nb = [1, 2\n", "cfg.toml"); });
  EXPECT_EQ(e.rfind("cfg.toml:2:", 0), 0u) << e;
}

TEST(Toml, AMissingFileSaysWhatKindOfFileWasMissing) {
  EXPECT_EQ(error_of([] { parse_toml_file("/nonexistent/x.toml", "study config"); }),
            "/nonexistent/x.toml: no such study config");
}

TEST(Toml, LocationsPointAtTheValue) {
  const toml::table t = parse_toml("# comment\nkey = 3\n", "f.toml");
  EXPECT_EQ(toml_location("f.toml", *t.get("key")), "f.toml:2:7");
  EXPECT_EQ(toml_location("f.toml", toml::value<int64_t>(1)), "f.toml");  // made, not parsed
}

TEST(Toml, ConfigPathsAreRelativeToTheConfigFolder) {
  EXPECT_EQ(resolve_config_path("../data/fits.csv", "configs"), "data/fits.csv");
  EXPECT_EQ(resolve_config_path("/abs/fits.csv", "configs"), "/abs/fits.csv");
  EXPECT_EQ(resolve_config_path("fits.csv", ""), "fits.csv");
}

}  // namespace
}  // namespace wristlab
