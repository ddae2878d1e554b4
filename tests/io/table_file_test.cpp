#include "wristlab/io/table_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

TEST(TableFile, FormatFollowsTheExtension) {
  EXPECT_EQ(table_format("a/b.sto"), TableFormat::kStorage);
  EXPECT_EQ(table_format("b.mot"), TableFormat::kMotion);
  EXPECT_EQ(table_format("b.csv"), TableFormat::kCsv);
  EXPECT_EQ(table_format("b.txt"), TableFormat::kCsv);
  EXPECT_EQ(table_format("sto"), TableFormat::kCsv);
}

CsvTable motion() {
  CsvTable t;
  t.header = {"time", "alpha", "tau_alpha"};
  t.rows = {{"0", format_double(std::numbers::pi / 2), "2"}, {"0.5", "-1", "3"}};
  return t;
}

TEST(TableFile, MotFilesAreWrittenInDegreesStoFilesInRadians) {
  test::TempDir dir;
  write_table_file(dir.file("m.mot"), motion(), "a motion");
  write_table_file(dir.file("m.sto"), motion(), "a motion");
  write_table_file(dir.file("m.csv"), motion(), "a motion");
  const std::string mot = test::read_text(dir.file("m.mot"));
  EXPECT_EQ(mot.rfind("a motion\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\n", 0), 0u) << mot;
  EXPECT_NE(test::read_text(dir.file("m.sto")).find("\ninDegrees=no\n"), std::string::npos);
  EXPECT_EQ(test::read_text(dir.file("m.csv")), "time,alpha,tau_alpha\n0,1.5707963267948966,2\n0.5,-1,3\n");
  // Whatever the format, the table read back is in radians (the .mot within 1e-12 rad of it).
  for (const char* name : {"m.mot", "m.sto", "m.csv"}) {
    const CsvTable t = read_table_file(dir.file(name));
    ASSERT_EQ(t.header, motion().header) << name;
    EXPECT_NEAR(t.number(0, 1), std::numbers::pi / 2, 1e-12) << name;
    EXPECT_NEAR(t.number(1, 1), -1.0, 1e-12) << name;
    EXPECT_EQ(t.number(1, 2), 3.0) << name;
  }
}

TEST(TableFile, ARefusedTableLeavesNoFile) {
  test::TempDir dir;
  CsvTable t = motion();
  t.rows[1][2] = "three";
  EXPECT_THROW(write_table_file(dir.file("m.sto"), t, "x"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.sto")));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 0);
}

TEST(TableFile, MissingFileIsNamed) {
  try {
    read_table_file("/nonexistent/x.mot");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.mot: cannot open file");
  }
}

}  // namespace
}  // namespace wristlab
