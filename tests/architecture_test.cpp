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

// A copy of what the check reads: the module list, the headers, the sources, the hypotheses.
void copy_tree(const fs::path& to) {
  for (const char* folder : {"cmake", "include", "src", "hypotheses"})
    fs::copy(kSource / folder, to / folder, fs::copy_options::recursive);
}

// Appends an include after the first line of a file of the copy.
void add_include(const fs::path& file, const std::string& header) {
  const std::string text = test::read_text(file.string());
  const auto eol = text.find('\n') + 1;
  std::ofstream(file) << text.substr(0, eol) << "#include \"" << header << "\"\n" << text.substr(eol);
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

TEST(Architecture, ALowerModuleIncludingAHigherOneIsRefusedWithFileAndLine) {
  TempDir dir;
  copy_tree(dir.path());
  ASSERT_EQ(check_includes(dir.path()).exit_code, 0);  // the copy is clean before the edit
  add_include(dir.path() / "include/wristlab/model/dynamics.hpp", "wristlab/study/runner.hpp");
  expect_refused(check_includes(dir.path()),
                 "include/wristlab/model/dynamics.hpp:2: model includes study "
                 "('wristlab/study/runner.hpp'); model may include only common, numerics");
}

TEST(Architecture, SourcesAndHypothesesAreCheckedToo) {
  TempDir dir;
  copy_tree(dir.path());
  add_include(dir.path() / "src/numerics/sine_fit.cpp", "wristlab/model/parameters.hpp");
  add_include(dir.path() / "hypotheses/work.cpp", "wristlab/execution/journal.hpp");
  const test::CommandResult r = check_includes(dir.path());
  expect_refused(r, "src/numerics/sine_fit.cpp:2: numerics includes model");
  expect_refused(r, "hypotheses/work.cpp:2: hypotheses includes execution");
  expect_refused(r, "check-includes: 2 problem(s)");
}

TEST(Architecture, HeadersOutsideAModuleFolderAndFlatIncludesAreRefused) {
  TempDir dir;
  copy_tree(dir.path());
  std::ofstream(dir.path() / "include/wristlab/loose.hpp") << "#pragma once\n";
  add_include(dir.path() / "src/io/csv.cpp", "wristlab/csv.hpp");
  add_include(dir.path() / "src/io/toml.cpp", "../model/parameters.hpp");
  const test::CommandResult r = check_includes(dir.path());
  expect_refused(r, "include/wristlab/loose.hpp: header outside a module folder");
  expect_refused(r, "src/io/csv.cpp:2: 'wristlab/csv.hpp' is not in a module folder");
  expect_refused(r, "src/io/toml.cpp:2: '../model/parameters.hpp': a project header is included as");
}

TEST(Architecture, AModuleListThatPointsUpwardIsRefused) {
  TempDir dir;
  copy_tree(dir.path());
  std::ofstream(dir.path() / "cmake/modules.txt", std::ios::app) << "common study\n";
  expect_refused(check_includes(dir.path()), "module 'common' is listed twice");
  std::ofstream(dir.path() / "cmake/modules.txt") << "common\nnumerics common model\nmodel common\n";
  expect_refused(check_includes(dir.path()), "'numerics' may include 'model', which is not listed above it");
}

}  // namespace
}  // namespace wristlab
