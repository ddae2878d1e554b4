#include "wristlab/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/atomic_file.hpp"

namespace wristlab {
namespace {

CsvTable parse(const std::string& text) {
  std::istringstream s(text);
  return read_csv(s, "t.csv");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, ReadsHeaderRowsCommentsAndBlankLines) {
  const CsvTable t = parse("# comment\n a , b\n\n1, 2.5\n-3e-2,+4\n");
  ASSERT_EQ(t.header, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.number(1, 0), -3e-2);
  EXPECT_EQ(t.number(1, 1), 4.0);
  EXPECT_EQ(t.line_numbers[1], 5u);
}

TEST(Csv, ErrorsNameLineRowAndColumn) {
  EXPECT_EQ(error_of(""), "t.csv: empty file (no header row)");
  EXPECT_EQ(error_of("a,a\n"), "t.csv:1: column 'a' appears twice in the header");
  EXPECT_EQ(error_of("a,,b\n"), "t.csv:1: header column 2 has no name");
  EXPECT_EQ(error_of("a,b\n1,2\n3\n"), "t.csv:3 (data row 2): 1 columns, the header has 2");
  const CsvTable t = parse("a,b\n1,2x\n,inf\n");
  EXPECT_THROW(t.number(0, 1), InputError);
  try {
    t.number(1, 1);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.csv:3 (data row 2), column 'b': 'inf' is not finite");
  }
  try {
    t.number(1, 0);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.csv:3 (data row 2), column 'a': '' is not a number");
  }
  EXPECT_THROW(t.column("c"), InputError);
}

TEST(Csv, FormatDoubleRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, -2.2250738585072014e-308, 6.02214076e23}) {
    std::istringstream s("x\n" + format_double(v) + "\n");
    EXPECT_EQ(read_csv(s, "x").number(0, 0), v);
  }
}

TEST(AtomicFile, FailedWriteLeavesTheOldFile) {
  test::TempDir dir;
  const std::string path = dir.file("sub/out.txt");
  write_file_atomically(path, [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(test::read_text(path), "first");
  EXPECT_THROW(write_file_atomically(path, [](std::ostream& o) {
                 o << "half";
                 throw InputError("boom");
               }),
               InputError);
  EXPECT_EQ(test::read_text(path), "first");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path() / "sub"), {}), 1);
}

// format_double() is defined as printf's %.17g: every output with 17 significant digits
// (predictions.csv, journals, recordings) must read as it did when snprintf wrote it.
TEST(Csv, FormattedDoublesArePrintfs17g) {
  std::vector<double> v = {0.0, -0.0, 1.0, 0.1, -2.5e-300, 5e-324, 1e21, 123456789.0,
                           std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  std::mt19937_64 rng(17);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isnan(d)) v.push_back(d);
  }
  for (double d : v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    ASSERT_EQ(format_double(d), buf);
    std::string appended = "x", expected = "x";
    append_number(appended, d);
    expected += std::isfinite(d) ? buf : "nan";
    ASSERT_EQ(appended, expected);
  }
  EXPECT_EQ(format_number(std::nan("")), "nan");
}

}  // namespace
}  // namespace wristlab
