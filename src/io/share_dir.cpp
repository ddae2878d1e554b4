#include "wristlab/io/share_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace fs = std::filesystem;

namespace {

// The folder of the running executable, or empty when the system does not say.
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return !a.empty() && fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

std::string share_dir() {
  if (const char* env = std::getenv("WRISTLAB_DATA_DIR"); env != nullptr && *env != '\0') {
    std::error_code ec;
    if (!fs::is_directory(env, ec))
      throw InputError(std::string("WRISTLAB_DATA_DIR=") + env + " is not a folder");
    return env;
  }
  const fs::path exe_dir = executable_dir();
  std::error_code ec;
  if (!exe_dir.empty()) {
    const fs::path installed = exe_dir.parent_path() / "share" / "wristlab";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  if (same_folder(exe_dir, WRISTLAB_BINARY_DIR) && fs::is_directory(WRISTLAB_SOURCE_DIR, ec))
    return WRISTLAB_SOURCE_DIR;
  throw InputError("no share folder (configs, data, plot scripts): set WRISTLAB_DATA_DIR, or install "
                   "wristlab so that ../share/wristlab lies beside its executable (looked in " +
                   (exe_dir.empty() ? std::string("<unknown executable folder>")
                                    : (exe_dir.parent_path() / "share" / "wristlab").string()) +
                   ")");
}

}  // namespace wristlab
