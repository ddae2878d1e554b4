#include "wristlab/io/share_dir.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// Sets WRISTLAB_DATA_DIR for one test and restores it after.
class DataDirVariable {
 public:
  explicit DataDirVariable(const char* value) {
    if (const char* old = getenv("WRISTLAB_DATA_DIR")) old_ = old;
    if (value) setenv("WRISTLAB_DATA_DIR", value, 1);
    else unsetenv("WRISTLAB_DATA_DIR");
  }
  ~DataDirVariable() {
    if (old_.empty()) unsetenv("WRISTLAB_DATA_DIR");
    else setenv("WRISTLAB_DATA_DIR", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

TEST(ShareDir, TheEnvironmentVariableWins) {
  test::TempDir dir;
  DataDirVariable v(dir.path().c_str());
  EXPECT_EQ(share_dir(), dir.path().string());
}

TEST(ShareDir, AVariableThatNamesNoFolderIsAnError) {
  DataDirVariable v("/nonexistent/share");
  try {
    share_dir();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "WRISTLAB_DATA_DIR=/nonexistent/share is not a folder");
  }
}

TEST(ShareDir, AProgramInTheBuildFolderUsesTheSourceTree) {
  // This test program runs from the build folder, which has no ../share/wristlab.
  DataDirVariable v(nullptr);
  EXPECT_TRUE(std::filesystem::equivalent(share_dir(), WRISTLAB_SOURCE_DIR));
}

}  // namespace
}  // namespace wristlab
