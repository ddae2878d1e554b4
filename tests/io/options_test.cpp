// The declared options (common/options.hpp): the strict reader, the resolved writer and the doc
// rows, all from one `fields` list, on a small struct of every field form.
#include <gtest/gtest.h>

#include <filesystem>

#include "wristlab/common/error.hpp"
#include "wristlab/io/options_doc.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"

namespace wristlab {
namespace {

enum class Shape { kRound, kSquareCut };
constexpr std::array<Spelling<Shape>, 2> option_spellings(Shape) {
  return {{{Shape::kRound, "round", "a circle"}, {Shape::kSquareCut, "square_cut", "a square"}}};
}

struct Inner {
  double gain = 2.0;
  template <class Fields>
  void fields(Fields& f) {
    f("gain", gain, Range{0.0, 10.0}, "N m/rad", "a gain");
  }
};

struct Sample {
  bool on = true;
  double length_m = 0.5;
  int count = 3;
  std::uint64_t seed = 7;
  std::vector<double> radii_deg{15.0, 22.5};
  Shape shape = Shape::kRound;
  std::vector<Shape> shapes{Shape::kRound};
  std::string label = "x";
  std::vector<std::string> names;
  std::string file;
  Inner inner;     // a sub-table
  Inner inlined;   // keys of this table
  double low = 0.0, high = 1.0;

  template <class Fields>
  void fields(Fields& f) {
    f("on", on, "a switch");
    f("length_m", length_m, Range{0.01, 2.0}, "m", "a length");
    f("count", count, Range{1, 100}, "", "a count");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "a seed");
    f("radii_deg", radii_deg, Range{0.0, 45.0}, "deg", "radii");
    f("shape", shape, "a shape");
    f("shapes", shapes, "shapes");
    f("label", label, "a label");
    f("names", names, "names");
    f.path("file", file, "a file");
    f("inner", inner, "a sub-table");
    f("", inlined, "");
    f("low", low, Range{-10.0, 10.0}, "", "low end");
    f("high", high, Range{-10.0, 10.0}, "", "high end");
  }
  std::string validate() const { return low < high ? "" : "high must be above low"; }
};

Sample read(const std::string& text, const std::string& base_dir = "/base") {
  const toml::table t = parse_toml(text, "s.toml");
  return read_options<Sample>(&t, "s.toml", "sample", base_dir);
}

std::string options_error(const std::string& text) {
  try {
    read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DeclaredOptions, AbsentKeysKeepTheInitialisers) {
  const Sample s = read("");
  EXPECT_TRUE(s.on);
  EXPECT_EQ(s.length_m, 0.5);
  EXPECT_EQ(s.radii_deg, (std::vector<double>{15.0, 22.5}));
  EXPECT_EQ(s.inner.gain, 2.0);
  EXPECT_EQ(s.file, "");
}

TEST(DeclaredOptions, EveryFormIsRead) {
  const Sample s = read(
      "on = false\nlength_m = 1\ncount = 9\nseed = 123456789012\nradii_deg = [1, 2.5]\nshape = \"square_cut\"\n"
      "shapes = [\"square_cut\", \"round\"]\nlabel = \"y\"\nnames = [\"a\", \"b\"]\nfile = \"f.csv\"\n"
      "gain = 3\n[inner]\ngain = 4\n");
  EXPECT_FALSE(s.on);
  EXPECT_EQ(s.length_m, 1.0);
  EXPECT_EQ(s.count, 9);
  EXPECT_EQ(s.seed, 123456789012u);
  EXPECT_EQ(s.radii_deg, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(s.shape, Shape::kSquareCut);
  EXPECT_EQ(s.shapes, (std::vector<Shape>{Shape::kSquareCut, Shape::kRound}));
  EXPECT_EQ(s.names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(std::filesystem::path(s.file), std::filesystem::path("/base/f.csv"));
  EXPECT_EQ(s.inlined.gain, 3.0);
  EXPECT_EQ(s.inner.gain, 4.0);
}

TEST(DeclaredOptions, BadValuesAreRefusedWithFileLineColumnAndKey) {
  EXPECT_EQ(options_error("length_m = 3\n"), "s.toml:1:12: key 'sample.length_m' must be a number in [0.01, 2]");
  EXPECT_EQ(options_error("count = 1.5\n"), "s.toml:1:9: key 'sample.count' must be an integer in [1, 100]");
  EXPECT_EQ(options_error("on = 1\n"), "s.toml:1:6: key 'sample.on' must be true or false");
  EXPECT_EQ(options_error("radii_deg = [1, 50]\n"),
            "s.toml:1:13: key 'sample.radii_deg' must be a non-empty array of numbers in [0, 45]");
  EXPECT_EQ(options_error("shape = \"oval\"\n"), "s.toml:1:9: key 'sample.shape': 'oval' is not one of round or square_cut");
  EXPECT_EQ(options_error("shape = 3\n"), "s.toml:1:9: key 'sample.shape' must be a string: one of round or square_cut");
  EXPECT_EQ(options_error("shapes = [\"round\", \"round\"]\n"), "s.toml:1:20: key 'sample.shapes': 'round' is listed twice");
  EXPECT_EQ(options_error("lenght_m = 1\n").substr(0, 41), "s.toml:1:1: unknown key 'sample.lenght_m'");
  EXPECT_EQ(options_error("[inner]\ngain = -1\n"), "s.toml:2:8: key 'sample.inner.gain' must be a number in [0, 10]");
  EXPECT_EQ(options_error("[inner]\ngian = 1\n").substr(0, 48), "s.toml:2:1: unknown key 'sample.inner.gian' (val");
}

TEST(DeclaredOptions, AnotherSpellingOfAnEnumWordIsRefusedWithTheRightOne) {
  EXPECT_EQ(options_error("shape = \"square-cut\"\n"), "s.toml:1:9: key 'sample.shape': 'square-cut' is spelled 'square_cut'");
}

TEST(DeclaredOptions, CrossFieldRulesRunOnceAtTheTable) {
  EXPECT_EQ(options_error("low = 2\nhigh = 1\n"), "s.toml:1:1: [sample] high must be above low");
}

TEST(DeclaredOptions, WrittenTableReadsBackToTheSameValues) {
  const Sample a = read("length_m = 0.1\nradii_deg = [0.1, 0.7]\nshape = \"square_cut\"\nnames = [\"q\"]\n"
                        "file = \"f.csv\"\n[inner]\ngain = 0.3\n");
  const toml::table written = options_table(a);
  // Every field is written, defaults included, and no other key.
  std::size_t keys = 0;
  for (const auto& kv : written) (void)kv, ++keys;
  EXPECT_EQ(keys, 14u);  // 12 fields of this table, the inlined table's gain and the sub-table
  const Sample b = read_options<Sample>(&written, "written", "sample", "/elsewhere");
  EXPECT_EQ(options_table(b), written);
  EXPECT_EQ(b.length_m, a.length_m);  // 0.1 is not exact: the text keeps every bit
  EXPECT_EQ(b.radii_deg, a.radii_deg);
  EXPECT_EQ(b.file, a.file);          // written absolute, so read from any folder
  EXPECT_EQ(b.inner.gain, a.inner.gain);
}

TEST(DeclaredOptions, DocRowsCarryDefaultsRangesUnitsAndSubTableKeys) {
  const std::vector<OptionRow> rows = option_rows<Sample>();
  ASSERT_EQ(rows.size(), 14u);
  EXPECT_EQ(rows[1].key, "length_m");
  EXPECT_EQ(rows[1].value, "0.5");
  EXPECT_EQ(rows[1].allowed, "[0.01, 2]");
  EXPECT_EQ(rows[1].unit, "m");
  EXPECT_EQ(rows[5].value, "\"round\"");
  EXPECT_EQ(rows[5].allowed, "round, square_cut");
  EXPECT_EQ(rows[10].key, "inner.gain");
  EXPECT_EQ(rows[11].key, "gain");
  const std::string md = options_markdown({{"k", "1", "[0, 1]", "", "a | b"}});
  EXPECT_NE(md.find("a \\| b"), std::string::npos) << md;  // a cell's '|' does not end it
}

}  // namespace
}  // namespace wristlab
