#include "wristlab/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <random>

#include "wristlab/common/error.hpp"

namespace wristlab {

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path + ": cannot create folder: " + ec.message());
  }
  std::random_device rd;
  const fs::path tmp = target.string() + ".tmp" + std::to_string(rd() % 1000000);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw InputError(path + ": write failed");
    out.close();
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(path + ": cannot rename temporary file: " + ec.message());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace wristlab
