// The module layout (cmake/modules.txt): the tree keeps the include direction, and
// scripts/check-includes catches each way of breaking it on a copy of the tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const fs::path kSource = WRISTLAB_SOURCE_DIR;

// Single-quoted for the shell (appended piecewise: GCC 12 warns falsely on "'" + string).
std::string quoted(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

test::CommandResult check_includes(const fs::path& root) {
  return test::run_command(quoted(kSource / "scripts" / "check-includes") + " --root " + quoted(root));
}

void expect_refused(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST(Architecture, TheTreeKeepsTheIncludeDirection) {
  const test::CommandResult r = check_includes(kSource);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("include direction respected"), std::string::npos) << r.out;
}

// A copy of what the check reads (the module list, the headers, the sources, the hypotheses),
// to break on purpose.
class ArchitectureOfACopy : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* folder : {"cmake", "include", "src", "hypotheses"})
      fs::copy(kSource / folder, dir_.path() / folder, fs::copy_options::recursive);
  }
  // Adds an include as line 2 of a file of the copy.
  void add_include(const std::string& file, const std::string& header) const {
    const fs::path path = dir_.path() / file;
    const std::string text = test::read_text(path.string());
    const auto eol = text.find('\n') + 1;
    std::ofstream(path) << text.substr(0, eol) << "#include \"" << header << "\"\n" << text.substr(eol);
  }
  void write(const std::string& file, const std::string& text, bool append = false) const {
    std::ofstream(dir_.path() / file, append ? std::ios::app : std::ios::trunc) << text;
  }
  test::CommandResult check() const { return check_includes(dir_.path()); }

 private:
  TempDir dir_;
};

TEST_F(ArchitectureOfACopy, ALowerModuleIncludingAHigherOneIsRefusedWithFileAndLine) {
  ASSERT_EQ(check().exit_code, 0);  // the copy is clean before the edit
  add_include("include/wristlab/model/dynamics.hpp", "wristlab/study/runner.hpp");
  expect_refused(check(), "include/wristlab/model/dynamics.hpp:2: model includes study "
                          "('wristlab/study/runner.hpp'); model may include only common, numerics");
}

TEST_F(ArchitectureOfACopy, SourcesAndHypothesesAreCheckedToo) {
  add_include("src/numerics/sine_fit.cpp", "wristlab/model/parameters.hpp");
  add_include("hypotheses/work.cpp", "wristlab/execution/journal.hpp");
  const test::CommandResult r = check();
  expect_refused(r, "src/numerics/sine_fit.cpp:2: numerics includes model");
  expect_refused(r, "hypotheses/work.cpp:2: hypotheses includes execution");
  expect_refused(r, "check-includes: 2 problem(s)");
}

TEST_F(ArchitectureOfACopy, HeadersOutsideAModuleFolderAndFlatIncludesAreRefused) {
  write("include/wristlab/loose.hpp", "#pragma once\n");
  add_include("src/io/csv.cpp", "wristlab/csv.hpp");
  add_include("src/io/toml.cpp", "../model/parameters.hpp");
  const test::CommandResult r = check();
  expect_refused(r, "include/wristlab/loose.hpp: header outside a module folder");
  expect_refused(r, "src/io/csv.cpp:2: 'wristlab/csv.hpp' is not in a module folder");
  expect_refused(r, "src/io/toml.cpp:2: '../model/parameters.hpp': a project header is included as");
}

TEST_F(ArchitectureOfACopy, AModuleListThatPointsUpwardIsRefused) {
  write("cmake/modules.txt", "common study\n", true);
  expect_refused(check(), "module 'common' is listed twice");
  write("cmake/modules.txt", "common\nnumerics common model\nmodel common\n");
  expect_refused(check(), "'numerics' may include 'model', which is not listed above it");
}

}  // namespace
}  // namespace wristlab
