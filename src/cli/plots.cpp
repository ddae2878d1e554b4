#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/share_dir.hpp"

extern char** environ;

namespace wristlab::cli {
namespace {

// Runs argv without a shell; returns the exit status (or -1 when it could not start).
int run_process(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The first interpreter that imports matplotlib: Debian's own, then python3 on PATH.
std::string find_matplotlib_python() {
  for (const char* py : {"/usr/bin/python3", "python3"})
    if (run_process({py, "-c", "import matplotlib"}, true) == 0) return py;
  return {};
}

}  // namespace

bool draw_plots(const std::string& script, const std::vector<std::string>& args, const std::string& who) {
  std::string path;
  try {
    path = (std::filesystem::path(share_dir()) / "scripts" / script).string();
  } catch (const InputError& e) {
    std::cerr << who << ": no plots: " << e.what() << "\n";
    return false;
  }
  if (!std::filesystem::exists(path)) {
    std::cerr << who << ": no plots: " << path << " not found\n";
    return false;
  }
  const std::string py = find_matplotlib_python();
  if (py.empty()) {
    std::cerr << who << ": no plots: no python3 that imports matplotlib (tried /usr/bin/python3, "
                 "python3); install python3-matplotlib or use --no-plots\n";
    return false;
  }
  std::vector<std::string> argv{py, path};
  argv.insert(argv.end(), args.begin(), args.end());
  if (run_process(argv, false) != 0) {
    std::cerr << who << ": the plot script failed (the numbers are written)\n";
    return false;
  }
  return true;
}

}  // namespace wristlab::cli
