#include "wristlab/io/share_dir.hpp"

#include <dlfcn.h>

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

// The folder of the file the library is loaded from: the executable for a program linked
// statically, the extension module for the Python package (build/python/wristlab/ or an
// installed P/lib/python3/dist-packages/wristlab/).
fs::path library_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&share_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path file = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : file.parent_path();
}

// Whether `dir` lies in the folder `root` (or is it).
bool inside(const fs::path& dir, const fs::path& root) {
  std::error_code ec;
  const fs::path r = fs::canonical(root, ec);
  if (ec || dir.empty()) return false;
  for (fs::path d = dir; !d.empty(); d = d.parent_path()) {
    if (d == r) return true;
    if (d == d.parent_path()) break;
  }
  return false;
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
  // A library loaded into another program (the Python package): from the build folder, the
  // source tree; installed, the share folder of the first ancestor that has one
  // (P/lib/python3/dist-packages/wristlab -> P/share/wristlab).
  const fs::path lib_dir = library_dir();
  if (!lib_dir.empty() && !same_folder(lib_dir, exe_dir)) {
    if (inside(lib_dir, WRISTLAB_BINARY_DIR) && fs::is_directory(WRISTLAB_SOURCE_DIR, ec))
      return WRISTLAB_SOURCE_DIR;
    // From the extension's own folder up: a wheel (pip install) carries the share folder inside
    // the package (site-packages/wristlab/share/wristlab).
    int levels = 0;
    for (fs::path d = lib_dir; !d.empty() && levels < 6; d = d.parent_path(), ++levels) {
      if (fs::is_directory(d / "share" / "wristlab", ec)) return (d / "share" / "wristlab").string();
      if (d == d.parent_path()) break;
    }
  }
  throw InputError("no share folder (configs, data, plot scripts): set WRISTLAB_DATA_DIR, or install "
                   "wristlab so that ../share/wristlab lies beside its executable (looked in " +
                   (exe_dir.empty() ? std::string("<unknown executable folder>")
                                    : (exe_dir.parent_path() / "share" / "wristlab").string()) +
                   ")");
}

}  // namespace wristlab
