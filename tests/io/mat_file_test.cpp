#include "wristlab/io/mat_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/table_file.hpp"

namespace wristlab {
namespace {

std::string data(const std::string& name) { return std::string(WRISTLAB_SOURCE_DIR) + "/tests/data/mat/" + name; }

std::string mat_error(const std::string& path) {
  try {
    read_mat_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The .mat files written by SciPy (tests/data/mat/make_mat_files.py) hold the numbers of
// recording.csv: every layout reads back to the CSV's cells exactly (17 digits both ways).
TEST(MatFile, EveryLayoutSciPyWritesReadsAsTheCsvTwin) {
  const CsvTable csv = read_csv_file(data("recording.csv"));
  for (const char* name : {"recording_v5.mat", "recording_struct.mat", "recording_v73.mat"}) {
    const CsvTable t = read_mat_file(data(name));
    ASSERT_EQ(t.header, csv.header) << name;
    ASSERT_EQ(t.rows.size(), csv.rows.size()) << name;
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t c = 0; c < t.header.size(); ++c) ASSERT_EQ(t.number(r, c), csv.number(r, c)) << name;
  }
  // A matrix: columns data(:,1) ..., the text variable left out.
  const CsvTable m = read_mat_file(data("recording_matrix.mat"));
  EXPECT_EQ(m.header, (std::vector<std::string>{"data(:,1)", "data(:,2)", "data(:,3)", "data(:,4)"}));
  EXPECT_EQ(m.number(123, 2), csv.number(123, 2));
}

TEST(MatFile, RefusesWithTheVariablesName) {
  EXPECT_EQ(mat_error(data("bad_complex.mat")), data("bad_complex.mat") + ": variable 'alpha' is complex; a recording is real");
  EXPECT_EQ(mat_error(data("bad_length.mat")),
            data("bad_length.mat") + ": variable 'alpha' has 10 samples, variable 'time' 11 (every vector and "
                                     "every matrix column has one length)");
  EXPECT_EQ(mat_error(data("bad_nan.mat")), data("bad_nan.mat") + ": variable 'alpha', element 7: nan is not a finite number");
  EXPECT_NE(mat_error(data("bad_logical.mat")).find("variable 'alpha' is logical"), std::string::npos);
  EXPECT_NE(mat_error(data("bad_cell.mat")).find("variable 'alpha' is a cell array"), std::string::npos);
  EXPECT_NE(mat_error(data("bad_struct_array.mat")).find("variable 'rec' is a struct array"), std::string::npos);
  EXPECT_NE(mat_error(data("bad_3d.mat")).find("variable 'alpha' has 3 dimensions"), std::string::npos);
  EXPECT_NE(mat_error(data("recording.csv")).find("recording.csv: not a MATLAB .mat file"), std::string::npos);
  EXPECT_EQ(mat_error("/nonexistent/x.mat"), "/nonexistent/x.mat: cannot open file");
}

TEST(MatFile, WrittenTablesReadBackBitForBitAndBadOnesLeaveNoFile) {
  test::TempDir dir;
  const CsvTable csv = read_csv_file(data("recording.csv"));
  write_table_file(dir.file("out.mat"), csv, "unused");
  const CsvTable back = read_table_file(dir.file("out.mat"));
  EXPECT_EQ(back.header, csv.header);
  for (std::size_t r = 0; r < csv.rows.size(); r += 17) EXPECT_EQ(back.number(r, 1), csv.number(r, 1));
  CsvTable bad = csv;
  bad.header[2] = "beta(1)";
  try {
    write_mat_file(dir.file("bad.mat"), bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("bad.mat") + ": column 'beta(1)' is not a MATLAB variable name");
  }
  bad = csv;
  bad.rows[5][3] = "x";
  EXPECT_THROW(write_mat_file(dir.file("bad.mat"), bad), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.mat")));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
}

}  // namespace
}  // namespace wristlab
